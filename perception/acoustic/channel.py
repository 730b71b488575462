"""Sound from the robots' speakers to one robot's two microphones.

Each emitting robot plays its Kasami code, one chip per sample. The sound travels at
``speed`` and loses amplitude with distance (spherical spreading, ``amplitude`` at
``ref_distance``); each microphone hears every code delayed by its own time of flight
(fractional delays applied exactly in the frequency domain) plus white field noise. The
senders' clocks differ from the listener's by a normal error of ``clock_error`` seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from perception.acoustic.codes import LENGTH, code_index, kasami_codes
from sim2d.controller import Pose2D, SensorFrame, SoundEmission

SAMPLE_RATE = 16000.0
SPEED_OF_SOUND = 343.0
MIC_SPACING = 0.1  # about the width of an ERS-7 head


class AcousticError(ValueError):
    """A signal or acoustic parameter that cannot be used; the message names the value."""


@dataclass(frozen=True)
class StereoSignal:
    """Two microphone channels: ``samples[0]`` left, ``samples[1]`` right; ``start_time`` is
    the listener's clock at sample 0."""

    samples: np.ndarray
    sample_rate: float
    start_time: float

    def __post_init__(self) -> None:
        s = self.samples
        if not isinstance(s, np.ndarray) or s.ndim != 2 or s.shape[0] != 2:
            shape = getattr(s, "shape", None)
            raise AcousticError(f"signal samples shape={shape}: expected (2, n) stereo samples")
        if not (math.isfinite(self.sample_rate) and self.sample_rate > 0):
            raise AcousticError(f"signal sample_rate={self.sample_rate!r}: not a positive rate")


@dataclass(frozen=True)
class Microphones:
    """Where the two microphones of a head are, and the head's heading, in the field frame."""

    left: tuple[float, float]
    right: tuple[float, float]
    heading: float

    @classmethod
    def on_head(cls, pose: Pose2D, pan: float, spacing: float = MIC_SPACING) -> Microphones:
        heading = pose.theta + pan
        lx, ly = -math.sin(heading) * spacing / 2, math.cos(heading) * spacing / 2
        return cls((pose.x + lx, pose.y + ly), (pose.x - lx, pose.y - ly), heading)


class AcousticChannel:
    def __init__(
        self,
        sample_rate: float = SAMPLE_RATE,
        speed: float = SPEED_OF_SOUND,
        mic_spacing: float = MIC_SPACING,
        noise_std: float = 1.0,
        amplitude: float = 1.0,
        ref_distance: float = 1.0,
        clock_error: float = 0.0,
        team_colors: tuple[str, str] = ("red", "blue"),
        seed: int = 0,
    ) -> None:
        for name, value in (
            ("sample_rate", sample_rate),
            ("speed", speed),
            ("mic_spacing", mic_spacing),
            ("ref_distance", ref_distance),
        ):
            if not (math.isfinite(value) and value > 0):
                raise AcousticError(f"acoustic {name}={value!r}: must be a positive number")
        for name, value in (("noise_std", noise_std), ("clock_error", clock_error)):
            if not (math.isfinite(value) and value >= 0):
                raise AcousticError(f"acoustic {name}={value!r}: must be zero or positive")
        self.sample_rate, self.speed, self.mic_spacing = sample_rate, speed, mic_spacing
        self.noise_std, self.amplitude, self.ref_distance = noise_std, amplitude, ref_distance
        self.clock_error, self.team_colors = clock_error, team_colors
        self.rng = np.random.default_rng(seed)

    @property
    def code_seconds(self) -> float:
        return LENGTH / self.sample_rate

    def received_amplitude(self, distance: float) -> float:
        return self.amplitude * self.ref_distance / max(distance, 0.1 * self.ref_distance)

    def window(self, sounds: tuple[SoundEmission, ...], max_range: float) -> tuple[float, int]:
        """Start time and length in samples of a recording that holds every code in full."""
        start = min(s.start_time for s in sounds) - 4 * self.clock_error - 0.002
        end = max(s.start_time for s in sounds) + self.code_seconds + max_range / self.speed
        end += 4 * self.clock_error + 0.002
        return start, int(math.ceil((end - start) * self.sample_rate))

    def record(
        self,
        sounds: tuple[SoundEmission, ...],
        mics: Microphones,
        start_time: float,
        n_samples: int,
    ) -> StereoSignal:
        """What the microphones hear from ``start_time`` on (the listener's clock)."""
        fs = self.sample_rate
        nfft = 1 << (n_samples + LENGTH).bit_length()
        codes = kasami_codes()
        freqs = np.fft.rfftfreq(nfft, 1.0 / fs)
        spectrum = np.zeros((2, len(freqs)), dtype=complex)
        offsets = self.rng.normal(0.0, self.clock_error, len(sounds)) if self.clock_error else None
        for i, s in enumerate(sounds):
            code = codes[code_index(s.sender.team, s.sender.number, self.team_colors)]
            c_spec = np.fft.rfft(code, nfft)
            emitted = s.start_time + (offsets[i] if offsets is not None else 0.0) - start_time
            for m, (mx, my) in enumerate((mics.left, mics.right)):
                d = math.hypot(s.position[0] - mx, s.position[1] - my)
                delay = emitted + d / self.speed
                gain = self.received_amplitude(d)
                spectrum[m] += gain * c_spec * np.exp(-2j * math.pi * freqs * delay)
        samples = np.fft.irfft(spectrum, nfft, axis=1)[:, :n_samples]
        if self.noise_std:
            samples = samples + self.rng.normal(0.0, self.noise_std, samples.shape)
        return StereoSignal(samples, fs, start_time)


def listener_mics(frame: SensorFrame, spacing: float = MIC_SPACING) -> Microphones:
    return Microphones.on_head(frame.pose, frame.head.pan, spacing)
