"""What every Tracer feature does with its document: read linked sub-shapes, make one undo step
that leaves the document as it was on failure, and persist a proxy that keeps no state."""

import contextlib

from ..api.errors import InvalidInputError


def linked_shape(link, what, prefix="Face", single_face=True):
    """The sub-shape a PropertyLinkSub value (obj, ['FaceN']) points to. Without a sub-name,
    the object's only face (or its whole shape when `single_face` is False)."""
    if not link or link[0] is None:
        raise InvalidInputError(f"{what}: nothing is linked")
    obj, subs = link
    subs = [s for s in ([subs] if isinstance(subs, str) else subs or []) if s]
    if not hasattr(obj, "Shape") or obj.Shape.isNull():
        raise InvalidInputError(f"{what}: {obj.Label} has no shape")
    if not subs:
        if not single_face:
            return obj.Shape
        faces = obj.Shape.Faces
        if len(faces) != 1:
            raise InvalidInputError(f"{what}: {obj.Label} has {len(faces)} faces; link one face ('FaceN')")
        return faces[0]
    if len(subs) != 1 or not subs[0].startswith(prefix):
        raise InvalidInputError(f"{what}: link exactly one {prefix.lower()} of {obj.Label}, not {subs}")
    try:
        return obj.Shape.getElement(subs[0])
    except Exception:
        raise InvalidInputError(f"{what}: {obj.Label} has no {subs[0]}") from None


@contextlib.contextmanager
def transaction(doc, name):
    """One undo step. On any failure the transaction is aborted and every object made inside
    it is removed (without undo, an abort keeps them), then the error propagates."""
    before = set(o.Name for o in doc.Objects)
    doc.openTransaction(name)
    try:
        yield
    except BaseException:
        doc.abortTransaction()
        for o in list(doc.Objects):
            if o.Name not in before:
                try:
                    doc.removeObject(o.Name)
                except Exception:
                    pass
        raise
    doc.commitTransaction()


@contextlib.contextmanager
def keeping_error(proxy):
    """Around a feature's execute(): its error is kept in proxy.last_error (the make* function
    re-raises it; FreeCAD itself only marks the object invalid) and raised on. FreeCAD 0.20 takes
    a NotImplementedError from execute() for "no execute" and would swallow it: it is raised as
    a plain error instead, so that the feature shows invalid."""
    proxy.last_error = None
    try:
        yield
    except Exception as e:
        proxy.last_error = e
        if isinstance(e, NotImplementedError):
            raise RuntimeError(str(e)) from e
        raise


def recompute_new(obj, what):
    """Recomputes a freshly made feature on its own; raises the error its execute() kept (a
    proxy's `last_error`: FreeCAD itself only marks the object invalid)."""
    obj.recompute()
    error = getattr(obj.Proxy, "last_error", None)
    if error is not None:
        raise error
    if not obj.isValid():
        from ..api.errors import TracerError

        raise TracerError(f"{what}: the feature did not recompute: {obj.State}")
    obj.purgeTouched()  # recomputed: the next document recompute need not run it again


def property_adder(obj):
    """add(kind, name, group, doc, value=None): adds a property to obj unless it has it already
    (a document of an older version gets the newer ones on restore), set to value if given."""

    def add(kind, name, group, doc, value=None):
        if name not in obj.PropertiesList:
            obj.addProperty(kind, name, group, doc)
            if value is not None:
                setattr(obj, name, value)

    return add


def attach_view_provider(obj, module, name):
    """Gives obj the view provider class `name` of Tracer.gui.<module> (nothing where the GUI
    modules cannot be imported)."""
    import importlib

    try:
        provider = getattr(importlib.import_module(f"..gui.{module}", __package__), name)
    except ImportError:
        return
    provider(obj.ViewObject)


class NoState:
    """Persistence of a proxy that keeps nothing (everything lives in the object's properties).
    FreeCAD 0.20 calls __getstate__/__setstate__, later versions dumps/loads."""

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    def dumps(self):
        return None

    def loads(self, state):
        return None
