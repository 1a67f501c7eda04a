"""View provider of the Track feature: icon, tree children, editing through the task panel."""

import FreeCAD
import FreeCADGui

from ..features.document import NoState
from . import icon


class ViewProviderTrack(NoState):
    """Set by Tracer.features.track on a Track's view object: ViewProviderTrack(obj.ViewObject)."""

    POINT_SIZE = 10.0  # a three-face Track's triple points

    def __init__(self, vobj):
        vobj.Proxy = self
        self.attach(vobj)
        # A new Track (not computed yet) draws its curves in the preferences' colour and width
        # (thick and red unless changed); a restored one keeps its own (Tracer.features.track
        # builds a new view provider on every document restore).
        try:
            obj = vobj.Object
            if not getattr(obj, "Frames", None) and not getattr(obj, "Samples", ""):
                from ..features import preferences

                color = preferences.rgb(preferences.value("CurveColor"))
                vobj.LineColor = color
                vobj.PointColor = color
                vobj.LineWidth = preferences.value("LineWidth")
                vobj.PointSize = self.POINT_SIZE
        except Exception:
            pass

    def attach(self, vobj):
        self.ViewObject = vobj
        self.Object = vobj.Object

    def getIcon(self):
        return icon("Tracer_Track")

    def claimChildren(self):
        obj = getattr(self, "Object", None)
        if obj is None:
            return []
        children = []
        for name in ("Frames", "Curves", "TriplePoints"):
            children += [o for o in (getattr(obj, name, None) or []) if o is not None]
        sheet = getattr(obj, "EventSheet", None)
        if sheet is not None:
            children.append(sheet)
        return children

    def updateData(self, obj, prop):
        pass

    def onChanged(self, vobj, prop):
        pass

    # --- editing: double click or "Edit Track" opens the task panel on this Track -----------
    EDIT_TEXT, EDIT_ICON = "Edit Track...", "Tracer_Track"

    def task(self, obj):
        """The task panel that edits obj."""
        from .task_track import TaskTrack

        return TaskTrack(track=obj)

    def setEdit(self, vobj, mode=0):
        if mode != 0:
            return None  # let FreeCAD handle the other modes (transform, colour)
        if FreeCADGui.Control.activeDialog():
            FreeCAD.Console.PrintWarning("Tracer: close the open task dialog before editing the Track\n")
            return False
        FreeCADGui.Control.showDialog(self.task(vobj.Object))
        return True

    def unsetEdit(self, vobj, mode=0):
        if mode != 0:
            return None
        FreeCADGui.Control.closeDialog()
        return True

    def doubleClicked(self, vobj):
        guidoc = FreeCADGui.getDocument(vobj.Object.Document.Name)
        if guidoc.getInEdit() is None and not FreeCADGui.Control.activeDialog():
            guidoc.setEdit(vobj.Object.Name, 0)
        else:
            FreeCAD.Console.PrintWarning("Tracer: close the open task dialog before editing the Track\n")
        return True

    def add_edit_actions(self, vobj, menu):
        """'Edit ...' (the task panel) and 'Time slider' in the context menu."""
        from PySide import QtGui

        edit = QtGui.QAction(QtGui.QIcon(icon(self.EDIT_ICON)), self.EDIT_TEXT, menu)
        edit.triggered.connect(lambda: self.doubleClicked(vobj))
        menu.addAction(edit)
        slider = QtGui.QAction(QtGui.QIcon(icon("Tracer_TimeSlider")), "Time slider", menu)
        obj = vobj.Object

        def show_slider():
            from . import time_slider

            time_slider.show(obj)

        slider.triggered.connect(show_slider)
        menu.addAction(slider)

    def setupContextMenu(self, vobj, menu):
        from PySide import QtGui

        self.add_edit_actions(vobj, menu)
        obj = vobj.Object
        timeline = QtGui.QAction(QtGui.QIcon(icon("Tracer_Timeline")), "Timeline plot", menu)

        def show_timeline():
            from . import timeline_view

            timeline_view.show(obj)

        timeline.triggered.connect(show_timeline)
        menu.addAction(timeline)
        from . import share_menu

        share_menu.add_actions(menu, obj)  # exports: STEP, CSV, animation

    def onDelete(self, vobj, subelements):
        """Deleting the Track also deletes what it generated (frames, curves, triple points,
        event sheet)
        unless something else uses them; in the same undo transaction as the Track."""
        doc = vobj.Object.Document
        for child in self.claimChildren():
            try:
                if doc.getObject(child.Name) is None or FreeCADGui.Selection.isSelected(child):
                    continue  # gone already, or deleted by the same command
                users = [o for o in child.InList if o is not vobj.Object]
                if not users:
                    doc.removeObject(child.Name)
            except Exception as e:  # never block the deletion of the Track itself
                FreeCAD.Console.PrintWarning(f"Tracer: could not delete {child.Name}: {e}\n")
        return True


class ViewProviderCurve(NoState):
    """Shows the Sketch as the feature's child, with the kind's icon."""

    def __init__(self, vobj):
        vobj.Proxy = self

    def attach(self, vobj):
        self.Object = vobj.Object

    def getIcon(self):
        return icon(f"Tracer_{self.Object.Kind}") if hasattr(self, "Object") else icon("Tracer")

    def claimChildren(self):
        obj = getattr(self, "Object", None)
        return [obj.Sketch] if obj is not None and obj.Sketch is not None else []
