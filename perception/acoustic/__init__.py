"""Acoustic robot detection: Kasami codes, a two-microphone channel and a correlating detector."""

from perception.acoustic.channel import AcousticChannel, AcousticError, Microphones, StereoSignal
from perception.acoustic.codes import code_index, kasami_codes
from perception.acoustic.detector import AcousticDetector

__all__ = [
    "AcousticChannel",
    "AcousticDetector",
    "AcousticError",
    "Microphones",
    "StereoSignal",
    "code_index",
    "kasami_codes",
]
