"""lot for Blender: mesh a vertex-only point cloud with local optimum triangulation.

The operator is ``bpy.ops.mesh.lot_triangulate`` (triangulate_op.py); the triangulation itself is
liblot, called through the ctypes binding ``lot.py`` that package.py copies beside this file
together with the library.
"""

bl_info = {
    "name": "lot: Triangulate Point Cloud",
    "author": "lot developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport > Object (or Mesh in Edit Mode) > Triangulate Point Cloud (lot)",
    "description": "Mesh a point cloud (a mesh of vertices without faces) through its points",
    "category": "Mesh",
}

import bpy  # noqa: E402 (bl_info must come first for Blender's add-on scanner)

from . import triangulate_op  # noqa: E402


def _menu_entry(self, _context):
    self.layout.separator()
    self.layout.operator(triangulate_op.MESH_OT_lot_triangulate.bl_idname)


_MENUS = (bpy.types.VIEW3D_MT_object, bpy.types.VIEW3D_MT_edit_mesh)


def register():
    triangulate_op.register()
    for menu in _MENUS:
        menu.append(_menu_entry)


def unregister():
    for menu in _MENUS:
        menu.remove(_menu_entry)
    triangulate_op.unregister()
