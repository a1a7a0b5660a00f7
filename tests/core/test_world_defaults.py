"""With obstacles, walls, sensing, communication graphs and mixed teams all off (the
defaults), every episode is the same, bit for bit, as before they existed."""

import json
from pathlib import Path

from recordings import make_again_at_the_recordings_simd

RECORDING = Path(__file__).parents[1] / "data" / "default_episodes.json"


def test_default_episodes_are_unchanged_bit_for_bit(tmp_path):
    """``tests/data/make_default_episodes.py``, run by this release at the recording's SIMD
    level, hashes every array of the recorded episodes (observations of both versions,
    rewards, every info, the global state, the end flags, four policies, five configurations,
    both backends) exactly as the recording did."""
    again = tmp_path / "default_episodes.json"
    make_again_at_the_recordings_simd(RECORDING.with_name("make_default_episodes.py"), again)
    recorded, made = json.loads(RECORDING.read_text()), json.loads(again.read_text())
    # infos gained a key ("collisions"); every recorded array is still there and equal
    assert set(recorded) <= set(made)
    changed = sorted(key for key in recorded if made[key] != recorded[key])
    assert not changed, changed
    assert len(recorded) > 400
