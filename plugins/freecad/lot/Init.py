# lot for FreeCAD, application side: FreeCAD runs this file at start-up, with or without the GUI,
# and puts this folder on sys.path, which is all a script needs for `import lot_freecad`. The
# add-on registers no file types or document objects, so there is nothing else to set up here.
