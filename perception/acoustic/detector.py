"""Finding teammates' codes in a stereo recording: who sent, from which bearing, how far.

Each microphone channel is cross-correlated (FFT) with every teammate's code. A sender is
detected when both channels peak within the largest possible inter-microphone delay of each
other and the peaks, in units of the correlation's noise spread, sum above ``threshold``.
The peak times are refined below one sample by band-limited (sinc) interpolation of the
correlation; their difference gives the bearing, their mean the time of flight when the
emission time is known from synchronised clocks.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import cast

import numpy as np

from perception.acoustic.channel import (
    MIC_SPACING,
    SAMPLE_RATE,
    SPEED_OF_SOUND,
    AcousticChannel,
    AcousticError,
    StereoSignal,
    listener_mics,
)
from perception.acoustic.codes import CODES_PER_TEAM, LENGTH, code_index, kasami_codes
from perception.percepts import AcousticDetection
from sim2d.controller import RobotId, SensorFrame
from sim2d.field import FieldGeometry
from sim2d.geometry import wrap_angle

FIELD_NOISE = 0.2  # default noise of the simulated channel (speaker amplitude 1 at 1 m)
_HALF = 8  # correlation samples either side of a peak used for interpolation
_GRID = np.linspace(-1.0, 1.0, 81)
_SINC = np.sinc(_GRID[:, None] - np.arange(-_HALF, _HALF + 1)[None, :])  # (81, 17)


class AcousticDetector:
    """Detects the codes of ``teammates`` (numbers) as heard by robot ``me``.

    ``detect(frame)`` simulates the recording with ``channel`` from the frame's sound
    emissions and detects; ``detect(signal, start_times)`` works on a given recording.
    """

    def __init__(
        self,
        me: RobotId,
        teammates: Sequence[int] = (1, 2, 3, 4),
        *,
        sample_rate: float = SAMPLE_RATE,
        speed: float = SPEED_OF_SOUND,
        mic_spacing: float = MIC_SPACING,
        threshold: float = 6.0,
        max_range: float | None = None,
        field: FieldGeometry | None = None,
        channel: AcousticChannel | None = None,
    ) -> None:
        self.me = me
        self.field = field or FieldGeometry()
        self.teammates = [n for n in teammates if n != me.number]
        self.sample_rate, self.speed, self.mic_spacing = sample_rate, speed, mic_spacing
        self.threshold = threshold
        self.max_range = max_range or self.field.diagonal + 2 * self.field.border
        self.channel = channel or AcousticChannel(
            sample_rate, speed, mic_spacing, noise_std=FIELD_NOISE
        )
        colors = self.field.team_colors
        other = colors[1] if me.team == colors[0] else colors[0]
        # every code that may sound on the field: teammates first (they are the answer), then
        # the opponents' and the silent numbers' codes, detected only to cancel them
        pairs = [(me.team, n) for n in self.teammates]
        pairs += [(other, n) for n in range(1, CODES_PER_TEAM)]
        pairs += [(me.team, n) for n in range(1, CODES_PER_TEAM) if (me.team, n) not in pairs]
        pairs = [p for p in pairs if p != (me.team, me.number)]
        self._rows = [n if team == me.team else -n for team, n in pairs]
        self._teammate_rows = self.teammates
        self._codes = set(self.teammates)
        self._table = kasami_codes()[[code_index(t, n, colors) for t, n in pairs]]
        self._spectra: dict[int, np.ndarray] = {}

    def detect(
        self,
        source: SensorFrame | StereoSignal,
        start_times: Mapping[int, float] | None = None,
        pan: float = 0.0,
    ) -> list[AcousticDetection]:
        """Detections in the body frame (bearing includes the head's ``pan``).

        With a ``SensorFrame`` the start times and pan come from the frame; with a signal,
        ``start_times`` maps teammate numbers to their emission times on the listener's
        clock (omit it without synchronised clocks: distances are then None).
        """
        if isinstance(source, SensorFrame):
            sounds = tuple(s for s in source.sounds if s.sender != self.me)
            if not sounds:
                return []
            start, n = self.channel.window(sounds, self.max_range)
            signal = self.channel.record(sounds, listener_mics(source, self.mic_spacing), start, n)
            start_times = {
                s.sender.number: s.start_time for s in sounds if s.sender.team == self.me.team
            }
            pan = source.head.pan
            return self._detect(signal, start_times, pan)
        return self._detect(source, start_times, pan)

    def _detect(
        self,
        signal: StereoSignal,
        start_times: Mapping[int, float] | None,
        pan: float,
    ) -> list[AcousticDetection]:
        fs = self.sample_rate
        if not math.isclose(signal.sample_rate, fs, rel_tol=1e-9):
            raise AcousticError(
                f"signal sample_rate={signal.sample_rate!r} Hz: this detector expects {fs:g} Hz"
            )
        n = signal.samples.shape[1]
        if n < LENGTH + 3:
            raise AcousticError(f"signal of {n} samples: shorter than one code ({LENGTH})")
        nfft = 1 << (n + LENGTH).bit_length()
        spec = np.fft.rfft(signal.samples.astype(np.float32), nfft, axis=1)  # (2, F)
        codes = self._all_spectra(nfft)  # (K, F)
        valid = n - LENGTH + 1
        windows = self._windows(signal, start_times, valid)
        reach = int(math.ceil(self.mic_spacing / self.speed * fs)) + 1
        phase = -2j * math.pi * np.arange(spec.shape[1]) / nfft
        found: dict[int, AcousticDetection] = {}
        open_rows = [r for r, (lo, hi) in enumerate(windows) if hi - lo >= 3]
        lags = np.arange(valid)
        outside = np.array([(lags < lo) | (lags >= hi) for lo, hi in windows])  # (K, valid)
        while open_rows:
            # single precision halves the FFT work; the peaks need far less precision
            prod = spec[None] * np.conj(codes[open_rows])[:, None]
            corr = np.fft.irfft(prod, nfft, axis=2)[..., :valid]  # (K', 2, valid)
            # the correlation's spread away from peaks, after cancelling the louder codes
            noise = 1.4826 * np.median(np.abs(corr), axis=2) + 1e-12  # (K', 2)
            peaks = _pair_peaks(corr, outside[open_rows], reach)  # (K', 2)
            pos, height = _refine(corr, peaks)  # (K', 2) each
            score = (height / noise).sum(axis=1) / math.sqrt(2)
            i = int(np.argmax(score))
            if score[i] < self.threshold:
                break
            row = open_rows.pop(i)
            fine = [(float(pos[i, m]), float(height[i, m])) for m in (0, 1)]
            found[row] = self._detection(row, fine, float(score[i]), signal, start_times, pan)
            for m in (0, 1):  # cancel this code's arrival at each microphone
                k, h = fine[m]
                spec[m] -= (h / LENGTH * codes[row] * np.exp(phase * k)).astype(spec.dtype)
        mine = {self._rows[i]: det for i, det in found.items() if self._rows[i] in self._codes}
        return [mine[n] for n in self.teammates if n in mine]

    def _detection(
        self,
        row: int,
        fine: list[tuple[float, float]],
        score: float,
        signal: StereoSignal,
        start_times: Mapping[int, float] | None,
        pan: float,
    ) -> AcousticDetection:
        fs = self.sample_rate
        delay = (fine[1][0] - fine[0][0]) / fs  # positive when the left microphone hears first
        sin_b = max(-1.0, min(1.0, delay * self.speed / self.mic_spacing))
        number = self._rows[row]
        t0 = None if start_times is None else start_times.get(number)
        distance = None
        if t0 is not None and number in self._codes:
            arrival = signal.start_time + (fine[0][0] + fine[1][0]) / 2 / fs
            distance = max(0.0, (arrival - t0) * self.speed)
        return AcousticDetection(number, wrap_angle(math.asin(sin_b) + pan), distance, score)

    def _windows(
        self, signal: StereoSignal, start_times: Mapping[int, float] | None, valid: int
    ) -> list[tuple[int, int]]:
        """Correlation lags to search per code: the flight-time window after a teammate's
        known emission time, else the whole recording."""
        fs = self.sample_rate
        out = []
        for row, number in enumerate(self._rows):
            t0 = None
            if start_times is not None and row < len(self._teammate_rows):
                t0 = start_times.get(number)
            if t0 is None:
                out.append((0, valid))
                continue
            first = (t0 - signal.start_time) * fs
            slack = 0.002 * fs
            lo = max(0, int(first - slack))
            out.append((lo, min(valid, int(first + self.max_range / self.speed * fs + slack) + 1)))
        return out

    def _all_spectra(self, nfft: int) -> np.ndarray:
        if nfft not in self._spectra:
            self._spectra[nfft] = np.fft.rfft(self._table.astype(np.float32), nfft, axis=1)
        return self._spectra[nfft]


def _pair_peaks(corr: np.ndarray, outside: np.ndarray, reach: int) -> np.ndarray:
    """Per code (K, 2, lags): the peak lags of the two channels, at most ``reach`` apart,
    with the largest sum, searching only lags not ``outside`` (K, lags) the window."""
    left, right = corr[:, 0], corr[:, 1]
    near = right.copy()  # the best right-channel value within reach of each lag
    for d in range(1, reach + 1):
        np.maximum(near[:, :-d], right[:, d:], out=near[:, :-d])
        np.maximum(near[:, d:], right[:, :-d], out=near[:, d:])
    k0 = np.argmax(np.where(outside, -np.inf, left + near), axis=1)
    around = np.clip(k0[:, None] + np.arange(-reach, reach + 1), 0, corr.shape[2] - 1)
    rows = np.arange(len(corr))[:, None]
    k1 = around[np.arange(len(corr)), np.argmax(right[rows, around], axis=1)]
    return np.stack([k0, k1], axis=1)


def _refine(corr: np.ndarray, peaks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sub-sample peak positions and heights (K, 2) by sinc interpolation of the samples
    around the integer ``peaks`` (K, 2) of ``corr`` (K, 2, lags)."""
    n = corr.shape[2]
    idx = np.clip(peaks[..., None] + np.arange(-_HALF, _HALF + 1), 0, n - 1)  # (K, 2, 17)
    # (numpy types the unpacked rows of an array as scalars)
    k_i, m_i = cast(tuple[np.ndarray, np.ndarray], np.indices(peaks.shape))
    values = corr[k_i[..., None], m_i[..., None], idx] @ _SINC.T  # (K, 2, 81)
    j = np.clip(np.argmax(values, axis=2), 1, len(_GRID) - 2)
    take = np.take_along_axis
    y0 = take(values, (j - 1)[..., None], 2)[..., 0]
    y1 = take(values, j[..., None], 2)[..., 0]
    y2 = take(values, (j + 1)[..., None], 2)[..., 0]
    den = y0 - 2 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        step = np.where(den < 0, 0.5 * (y0 - y2) / den, 0.0)
    step = np.clip(step, -1.0, 1.0)
    return peaks + _GRID[j] + step * (_GRID[1] - _GRID[0]), y1
