"""What one camera sees: the field's features in the body frame, clipped to the image and
hidden by nearer robots, in one compiled call a frame (``fast_view``) that the geometric
mode's frames, the renderer and the evaluation (through ``scene.Scene``) all ask."""
