"""The image mode: render the camera's pixels (``render``), then find the percepts in them
as the 2008 robots did (``pipeline.ImagePerception``: colour table, scan lines, ``detect``)."""
