"""The bundled kitchen recordings are exactly what their generator makes."""

from pathlib import Path

from studies.kitchen_recording import main


def test_bundled_recordings_are_what_the_generator_makes(tmp_path):
    main(out=str(tmp_path), scene="scenes/kitchen.yaml")
    for name in ("kitchen_operator.csv", "kitchen_skeleton.csv"):
        assert (tmp_path / name).read_bytes() == Path(f"scenes/recordings/{name}").read_bytes()
