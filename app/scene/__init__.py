"""The viser 3D view: the scene (bodies, rays, bands, sensor, top view, hallway) and the GUI.

:class:`~app.scene.view.SceneView` owns the viser server and one render thread that draws the
runtime's latest snapshot; every node is created once and then only has its properties updated,
inside ``server.atomic()``, once per frame.
"""
