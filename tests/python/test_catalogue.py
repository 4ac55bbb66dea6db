"""lavender.Env on a world of its own catalogue (docs/catalogue.md): models
from mesh files, levels of detail made at load time, labels by kind."""

import os
from pathlib import Path

import numpy as np
import pytest

import lavender

ROOT = Path(os.environ.get("LAVENDER_SOURCE_DIR", Path(__file__).resolve().parents[2]))
PLANTS = ROOT / "assets" / "plants"


def write_world(tmp_path, kind="crop"):
    # The shipped meshes as another team's files: only the fine mesh, the
    # other levels made by meshoptimizer; a weed as the crop.
    (tmp_path / "catalogue.yaml").write_text(
        "models:\n"
        f"  - {{name: tuft, kind: {kind}, group: tall, mesh: {PLANTS / 'weed_grass_0_lod0.ply'}}}\n"
        f"  - {{name: bush, kind: {kind}, group: tall, mesh: {PLANTS / 'lavender_mature_1_lod0.ply'}}}\n")
    (tmp_path / "world.yaml").write_text(
        "rows: {count: 3, length_m: 4, pitch_m: 2.2}\n"
        "plants: {catalogue: catalogue.yaml, growth_stage: tall, size_scale: 0.8}\n")
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text("name: own_models\nworld: {file: world.yaml}\ncorridors: [0]\n"
                        "monitors: {time_limit_s: 1.0}\nperception: {segmenter: oracle}\ncontroller: {mode: robust}\n")
    return scenario


def test_an_env_on_a_world_of_its_own_models_sees_them_as_crop(tmp_path):
    env = lavender.Env(str(write_world(tmp_path)))
    obs, info = env.reset()
    crop = obs["labels"] == lavender.LABELS["lavender"]
    assert crop.sum() > 500
    np.testing.assert_array_equal(obs["mask"], crop.astype(np.uint8))
    obs, reward, terminated, truncated, info = env.step(None)
    assert not terminated


def test_a_bad_catalogue_raises_with_the_programs_message(tmp_path):
    with pytest.raises(lavender.InputError, match=r"catalogue.yaml: models\[0\].kind: must be one of crop, weed, got tree"):
        lavender.Env(str(write_world(tmp_path, kind="tree")))
