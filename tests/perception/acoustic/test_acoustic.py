import math

import numpy as np
import pytest

from perception.acoustic import (
    AcousticChannel,
    AcousticDetector,
    AcousticError,
    Microphones,
    StereoSignal,
    code_index,
    kasami_codes,
)
from perception.acoustic.codes import m_sequence
from sim2d.controller import Pose2D, RobotId, SoundEmission

ME = RobotId("red", 1)


def test_m_sequence_is_maximal_and_balanced():
    bits = m_sequence()
    assert len(bits) == 1023 and bits.sum() == 512


def test_kasami_codes_correlate_little_with_each_other_at_any_shift():
    codes = kasami_codes()
    assert codes.shape == (32, 1023)
    spectra = np.fft.fft(codes[:10], axis=1)
    for i in range(10):
        for j in range(10):
            r = np.fft.ifft(spectra[i] * np.conj(spectra[j])).real
            if i == j:
                assert r[0] == pytest.approx(1023)
                r[0] = 0
            assert np.abs(r).max() <= 33 + 1e-6


def test_each_robot_has_its_own_code():
    indices = {code_index(t, n) for t in ("red", "blue") for n in range(1, 5)}
    assert len(indices) == 8
    with pytest.raises(ValueError, match="team='green'"):
        code_index("green", 1)


def record(sounds, pose=None, pan=0.0, noise=0.0, clock=0.0, seed=0):
    ch = AcousticChannel(noise_std=noise, clock_error=clock, seed=seed)
    start, n = ch.window(tuple(sounds), 8.0)
    return ch.record(tuple(sounds), Microphones.on_head(pose or Pose2D(), pan), start, n)


@pytest.mark.parametrize("bearing_deg", [-50.0, -10.0, 0.0, 25.0, 55.0])
def test_sender_bearing_and_distance_from_a_clean_recording(bearing_deg):
    b, d = math.radians(bearing_deg), 3.0
    sig = record([SoundEmission(RobotId("red", 3), (d * math.cos(b), d * math.sin(b)), 1.0)])
    (det,) = AcousticDetector(ME).detect(sig, {3: 1.0})
    assert det.sender == 3
    assert math.degrees(det.bearing) == pytest.approx(bearing_deg, abs=1.0)
    assert det.distance == pytest.approx(d, abs=0.03)


def test_three_senders_in_noise_are_told_apart_and_silent_ones_not_reported():
    rng = np.random.default_rng(5)
    pos = {2: (2.0, 1.0), 3: (4.0, -1.5), 4: (1.0, -0.5)}
    sounds = [SoundEmission(RobotId("red", 2), pos[2], 1.0)]
    sounds += [SoundEmission(RobotId("blue", 2), pos[3], 1.0 + rng.uniform(0, 0.01))]
    sounds += [SoundEmission(RobotId("red", 4), pos[4], 1.0)]
    sig = record(sounds, noise=1.0, clock=0.0003, seed=2)  # about -7 dB per chip at 2.2 m
    found = {d.sender: d for d in AcousticDetector(ME).detect(sig, {2: 1.0, 3: 1.0, 4: 1.0})}
    assert set(found) == {2, 4}
    for n in (2, 4):
        assert found[n].distance == pytest.approx(math.hypot(*pos[n]), abs=0.35)
        assert found[n].bearing == pytest.approx(math.atan2(pos[n][1], pos[n][0]), abs=0.1)


def test_without_emission_times_distance_is_unknown():
    sig = record([SoundEmission(RobotId("red", 2), (2.0, 0.0), 1.0)])
    (det,) = AcousticDetector(ME).detect(sig)
    assert det.distance is None


def test_head_pan_turns_the_bearing_into_the_body_frame():
    sig = record([SoundEmission(RobotId("red", 2), (2.0, 2.0), 1.0)], pan=0.5)
    (det,) = AcousticDetector(ME).detect(sig, {2: 1.0}, pan=0.5)
    assert det.bearing == pytest.approx(math.pi / 4, abs=0.03)


def test_detect_straight_from_a_sensor_frame(frame):
    sounds = (SoundEmission(RobotId("red", 3), (1.0, 1.0), 0.5),)
    f = frame(x=-1.0, sounds=sounds, me=ME)
    (det,) = AcousticDetector(ME).detect(f)
    assert det.sender == 3
    assert det.distance == pytest.approx(math.hypot(2.0, 1.0), abs=0.03)
    assert AcousticDetector(ME).detect(frame(me=ME)) == []


def test_wrong_sample_rate_names_the_value():
    sig = StereoSignal(np.zeros((2, 2000)), 44100.0, 0.0)
    with pytest.raises(AcousticError, match="sample_rate=44100.0"):
        AcousticDetector(ME).detect(sig)
    with pytest.raises(AcousticError, match=r"shape=\(3, 10\)"):
        StereoSignal(np.zeros((3, 10)), 16000.0, 0.0)
    with pytest.raises(AcousticError, match="noise_std=-1"):
        AcousticChannel(noise_std=-1)
