"""Prepare Benedikt Bitterli's rendering resources (Mitsuba XML) for this project's pipeline: a deterministic copy
with every edit listed here (and in docs/DATA.md), so that Mitsuba 3 loads them and the G-buffers can read them.

    python -m rtdenoise.data_gen.prepare_scenes SRC_DIR DST_DIR [--only NAME ...]

SRC_DIR/<name>/ holds a scene as Bitterli distributes it (https://benedikt-bitterli.me/resources/, "Mitsuba"
download, unpacked: scene.xml, models/, textures/, LICENSE.txt). DST_DIR/<name>/scene.xml is the prepared file;
every mesh and texture it names is hard-linked (or copied) next to it, so DST_DIR/<name> is self-contained.
Nothing is downloaded. Scenes of SRC_DIR not in ``RECIPES`` are skipped; a new scene is one more Recipe.

Edits of every scene (Mitsuba 3 rejects the properties, or they are ours to choose):
- film: drop properties Mitsuba 3's ``hdrfilm`` does not know (``banner``, ``high_quality_edges``, ``attachLog``).
  Mitsuba 3 upgrades the rest of a version-0.5 file itself (camelCase names, ``toWorld``, ``intIOR``, ...).

Per-scene edits that apply only where a file the XML names is absent from SRC_DIR (public mirrors of the scenes
miss their largest files): a shape whose mesh is absent is dropped; an absent environment map becomes a
``constant`` emitter; an absent bitmap becomes a constant colour. With the complete download none of them applies.
Geometry, materials, lights and the sensor are otherwise untouched.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

# film properties of Mitsuba 0.6 that Mitsuba 3's hdrfilm rejects as unreferenced
FILM_PROPERTIES_DROPPED = ("banner", "high_quality_edges", "highQualityEdges", "attachLog")


@dataclass(frozen=True)
class Recipe:
    """One scene: where it comes from, its licence, and the replacements for files a mirror may lack."""

    title: str
    author: str
    licence: str  # "CC-BY 3.0" or "CC0"
    # mesh filename -> dropped when absent; texture / envmap filename -> constant RGB used when absent
    absent_textures: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    absent_envmaps: dict[str, tuple[float, float, float]] = field(default_factory=dict)


RECIPES: dict[str, Recipe] = {
    "cornell-box": Recipe("Cornell Box", "Benedikt Bitterli", "CC0"),
    "dining-room": Recipe("The Breakfast Room", "Wig42", "CC-BY 3.0",
                          absent_envmaps={"textures/envmap.hdr": (12.0, 12.0, 12.0)}),
    "kitchen": Recipe("Country Kitchen", "Jay-Artist", "CC-BY 3.0"),
    "bathroom2": Recipe("Salle de bain", "nacimus", "CC-BY 3.0",
                        absent_textures={"textures/WoodPanel.png": (0.35, 0.22, 0.12)}),
    "staircase": Recipe("The Wooden Staircase", "Wig42", "CC-BY 3.0"),
    "classroom": Recipe("Japanese Classroom", "NovaZeeke", "CC-BY 3.0",
                        absent_envmaps={"textures/spaichingen_hill_2k.exr": (5.0, 5.0, 5.0)}),
    "glass-of-water": Recipe("Glass of Water", "aXel", "CC0"),
    "lamp": Recipe("Little Lamp", "UP3D", "CC0"),
}


def _string(node: ET.Element, name: str) -> ET.Element | None:
    return next((c for c in node if c.tag == "string" and c.get("name") == name), None)


def _rgb(name: str, value: tuple[float, float, float]) -> ET.Element:
    return ET.Element("rgb", {"name": name, "value": ", ".join(f"{v:g}" for v in value)})


def prepare_tree(root: ET.Element, src: Path, recipe: Recipe) -> tuple[list[str], list[str]]:
    """Apply the edits to ``root`` in place; returns (edits made, one line each; filenames the result names)."""
    edits: list[str] = []
    parents = {c: p for p in root.iter() for c in p}

    for film in root.iter("film"):
        for prop in list(film):
            if prop.get("name") in FILM_PROPERTIES_DROPPED:
                film.remove(prop)
                edits.append(f"film: dropped {prop.get('name')!r} (unknown to Mitsuba 3)")

    for node in list(root.iter()):
        fn = _string(node, "filename")
        if fn is None or (src / fn.get("value")).is_file():
            continue
        path = fn.get("value")
        parent = parents[node]
        if node.tag == "shape":
            parent.remove(node)
            edits.append(f"shape {node.get('id') or ''} {path}: dropped (mesh absent)".replace("  ", " "))
        elif node.tag == "emitter" and node.get("type") == "envmap" and path in recipe.absent_envmaps:
            const = ET.Element("emitter", {"type": "constant"})
            const.append(_rgb("radiance", recipe.absent_envmaps[path]))
            parent[list(parent).index(node)] = const
            edits.append(f"envmap {path}: absent -> constant emitter, radiance {recipe.absent_envmaps[path]}")
        elif node.tag == "texture" and path in recipe.absent_textures:
            rgb = _rgb(node.get("name") or "reflectance", recipe.absent_textures[path])
            parent[list(parent).index(node)] = rgb
            edits.append(f"texture {path}: absent -> constant rgb {recipe.absent_textures[path]}")
        else:
            raise FileNotFoundError(f"{src / path}: named by the scene and absent, and the recipe has no replacement")

    names = sorted({fn.get("value") for node in root.iter() if (fn := _string(node, "filename")) is not None})
    return edits, names


def _link_or_copy(a: Path, b: Path) -> None:
    b.parent.mkdir(parents=True, exist_ok=True)
    if b.exists() and os.path.samefile(a, b):
        return  # prepared before: leave the link (a renderer may be reading it)
    tmp = b.with_name(b.name + ".tmp")
    try:
        os.link(a, tmp)
    except OSError:
        shutil.copyfile(a, tmp)
    os.replace(tmp, b)


def prepare_scene(src: Path, dst: Path, recipe: Recipe) -> list[str]:
    """Write dst/scene.xml (edited) and link every file it names; returns the edits made."""
    parser = ET.XMLParser(target=ET.TreeBuilder(insert_comments=True))
    tree = ET.parse(src / "scene.xml", parser)
    edits, names = prepare_tree(tree.getroot(), src, recipe)
    dst.mkdir(parents=True, exist_ok=True)
    for name in names:
        _link_or_copy(src / name, dst / name)
    if (src / "LICENSE.txt").is_file():
        _link_or_copy(src / "LICENSE.txt", dst / "LICENSE.txt")
    header = ET.Comment(f" '{recipe.title}' by {recipe.author} ({recipe.licence}), from Benedikt Bitterli's rendering "
                        "resources; prepared by rtdenoise.data_gen.prepare_scenes from scene.xml; edits:\n     "
                        + ("\n     ".join(edits) if edits else "none") + " ")
    header.tail = "\n"
    tree.getroot().insert(0, header)
    tmp = dst / "scene.xml.tmp"
    tree.write(tmp, encoding="utf-8", xml_declaration=True)
    os.replace(tmp, dst / "scene.xml")
    return edits


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("src", type=Path, help="folder of <name>/scene.xml as downloaded")
    p.add_argument("dst", type=Path, help="output folder (e.g. data/scenes/bitterli)")
    p.add_argument("--only", nargs="*", default=None, metavar="NAME")
    a = p.parse_args(argv)
    names = [n for n in RECIPES if (a.src / n / "scene.xml").is_file() and (a.only is None or n in a.only)]
    if not names:
        print(f"prepare_scenes: no scene of {sorted(RECIPES)} under {a.src}", file=sys.stderr)
        return 2
    for n in names:
        edits = prepare_scene(a.src / n, a.dst / n, RECIPES[n])
        print(f"{n}: {len(edits)} edits -> {a.dst / n / 'scene.xml'}")
        for e in edits:
            print(f"  {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
