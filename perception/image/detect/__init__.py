"""Percepts from scan-line segments: ball, goals and posts, beacons, field lines, robots."""

from perception.image.detect.context import Blob, VisionContext, blobs_by_class

__all__ = ["Blob", "VisionContext", "blobs_by_class"]
