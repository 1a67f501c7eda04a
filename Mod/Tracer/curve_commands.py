"""Workbench commands of the curves on surfaces (Tracer.curves): one command per curve kind.
Imported by commands.py; registers its commands with FreeCADGui."""

TOOLBAR = []  # command names, in toolbar order
MENU = []
