"""Scene dicts round-trip with the scene files of the repository and the docs:
the file, its JSON loaded as a dict, and the CLI give the same image; a file
the CLI refuses raises the CLI's message with the documented exception."""
import json
import re
import shutil
from pathlib import Path

import pytest

import shadelab
from conftest import SOURCE_DIR, cli_error, run

SMALL = "24x16"


def scene_files():
    files = sorted((SOURCE_DIR / "tests/corpus/scene").glob("*.json"))
    files += sorted((SOURCE_DIR / "tests/fuzz/corpus/fuzz_scene_json").glob("*.json"))
    return files


def doc_scenes():
    """Every ```json block of docs/*.md that is a scene (an object), i.e. all but
    those the docs mark `<!-- not a scene -->` on the line before (an API's answer)."""
    out = []
    for md in sorted((SOURCE_DIR / "docs").glob("*.md")):
        for i, (mark, block) in enumerate(re.findall(r"(<!-- not a scene -->\n)?```json\n(.*?)```", md.read_text(), re.S)):
            if not mark:
                out.append(pytest.param(block, id=f"{md.name}#{i}"))
    return out


def test_the_repository_has_scene_files():
    assert len(scene_files()) > 10 and len(doc_scenes()) >= 1


def expected_exception(proc, message):
    """The documented mapping of the CLI's exit codes: 2 (usage) -> ValueError;
    3 (input) -> OSError when the file cannot be opened, else ValueError."""
    if proc.returncode == 3 and re.search(r"cannot open|no such file|is a directory|not a regular file", message):
        return OSError
    return ValueError


@pytest.mark.parametrize("path", scene_files(), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_scene_file(cli, tmp_path, path):
    proc = run(cli, "render", "--scene", path, "-o", tmp_path / "cli.pfm", check=False)
    if proc.returncode != 0:
        message = cli_error(proc)
        with pytest.raises(expected_exception(proc, message)) as e:
            shadelab.render(str(path))
        assert str(e.value) == message
        return
    # same image as the CLI, at a small size
    run(cli, "render", "--scene", path, "--size", SMALL, "-o", tmp_path / "small.pfm")
    w, h = map(int, SMALL.split("x"))
    frame = shadelab.render(str(path), image={**_image_of(path), "width": w, "height": h})
    frame.to_pfm(str(tmp_path / "py.pfm"))
    assert (tmp_path / "py.pfm").read_bytes() == (tmp_path / "small.pfm").read_bytes()
    # the file's JSON as a dict renders the same (relative paths: from the file's folder)
    data = json.loads(path.read_text(encoding="utf-8-sig"))
    if "model" in data:
        data["model"] = str((path.parent / data["model"]))
    data["image"] = {**data.get("image", {}), "width": w, "height": h}
    assert shadelab.render(data).color.tobytes() == frame.color.tobytes()


def _image_of(path):
    data = json.loads(path.read_text(encoding="utf-8-sig"))
    return data.get("image", {}) if isinstance(data, dict) else {}


@pytest.mark.parametrize("block", doc_scenes())
def test_doc_scene(cli, tmp_path, block, monkeypatch):
    data = json.loads(block)
    if "model" in data:  # the docs name a model made with `shadelab gen`: make it
        shape = Path(data["model"]).stem
        run(cli, "gen", shape, "-o", tmp_path / data["model"])
    scene = tmp_path / "scene.json"
    data["image"] = {**data.get("image", {}), "width": 32, "height": 24}
    scene.write_text(json.dumps(data))
    run(cli, "render", "--scene", scene, "-o", tmp_path / "cli.pfm")
    monkeypatch.chdir(tmp_path)
    shadelab.render(data).to_pfm("py.pfm")
    assert (tmp_path / "py.pfm").read_bytes() == (tmp_path / "cli.pfm").read_bytes()
    assert shadelab.render(str(scene)).color.tobytes() == shadelab.render(data).color.tobytes()
