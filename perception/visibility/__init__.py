"""What one camera sees: the field's features in the body frame, clipped to the image and
hidden by nearer robots (``scene`` for the renderer and the evaluation, ``fast_view`` for
the geometric mode)."""
