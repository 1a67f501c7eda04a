"""Where FreeCAD 0.20 (Debian 12: OCCT 7.6, Python 3.11) and FreeCAD 1.0 (Debian 13: OCCT 7.8,
Python 3.13, pivy 0.6.10) differ, in one place: the rest of the workbench calls these instead
of testing versions itself.

- Coin nodes: under 1.0 a node reached from Python (`vobj.RootNode.getChild(i)`) is wrapped by
  pivy's SWIG module only once `pivy.coin` is imported; before that it raises
  "No SWIG wrapped library loaded". `root_node` imports it first.
- Spreadsheet cells: `sheet.getContents` gives a text cell with its leading apostrophe in 1.0
  ("'Faces"), without it in 0.20 ("Faces"); `cell_text` gives what the cell shows in both.

Qt comes through FreeCAD's own `PySide` module in both (PySide2 under Qt 5.15), so nothing
here. Sketches are placed, never attached, so the 1.0 rename of `Support` to
`AttachmentSupport` does not concern the workbench.
"""

import FreeCAD


def _version():
    parts = []
    for p in FreeCAD.Version()[:2]:
        try:
            parts.append(int(p))
        except ValueError:
            parts.append(0)
    return tuple(parts)


VERSION = _version()  # (0, 20), (1, 0), ...


def root_node(vobj):
    """The view object's Coin root, with pivy's wrappers loaded so that its children (and their
    fields) can be read from Python; None when there is none (no GUI, no view object)."""
    if vobj is None:
        return None
    from pivy import coin  # noqa: F401  (loads the SWIG wrappers of Coin's node types)

    return getattr(vobj, "RootNode", None)


def node_type(node):
    """The Coin type name of a node ('Transform', 'Switch', 'Separator', ...)."""
    return node.getTypeId().getName().getString()


def coin_child(vobj, type_name, first_only=False):
    """The first child of the view object's Coin root of type `type_name`, or None (first_only:
    only the root's first child is looked at)."""
    try:
        root = root_node(vobj)
        count = root.getNumChildren() if root is not None else 0
        for i in range(min(count, 1) if first_only else count):
            child = root.getChild(i)
            if node_type(child) == type_name:
                return child
    except (AttributeError, ImportError, RuntimeError):
        pass
    return None


def cell_text(sheet, address):
    """A Spreadsheet cell's contents as typed, without the apostrophe FreeCAD 1.0 puts before
    text ('' for an empty cell); a formula keeps its '='."""
    contents = sheet.getContents(address)
    if VERSION >= (0, 21) and contents.startswith("'"):
        return contents[1:]
    return contents


def has_assembly():
    """True where FreeCAD has the Assembly workbench of 1.0 (its Assembly::AssemblyObject, the
    OndselSolver, its JointObject and UtilsAssembly modules); 0.20 has none."""
    if VERSION < (1, 0):
        return False
    try:
        import JointObject  # noqa: F401
        import UtilsAssembly  # noqa: F401
    except ImportError:
        return False
    return hasattr(JointObject, "JointTypes")
