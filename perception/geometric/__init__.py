"""The geometric mode: percepts straight from what the camera sees (``perception.visibility``)
with the errors of a model fitted to the image mode (``noise``, drawn by ``errors``), in one
kernel call a frame (``frame``) between C steps (``glue``); ``fast_camera.GeometricPerception``
is the camera."""
