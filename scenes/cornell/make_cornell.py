#!/usr/bin/env python3
"""Writes the Cornell box's seven OBJ meshes (run from this directory): the room and its
two blocks as measured by the Cornell Program of Computer Graphics ("Cornell Box Data",
https://www.graphics.cornell.edu/online/box/data.html), in millimetres, y up. Every
quadrilateral of the data is split into two triangles along its first diagonal; the
blocks have no bottom face, as in the data. The light (130 × 105 mm, its corners at x
213–343, z 227–332) is not a mesh: cornell.toml makes it a rectangle area light, 0.1 mm
below the ceiling (548.7 rather than the data's 548.8) so that the two do not coincide.
"""

from pathlib import Path

PARTS = {
    "floor": [[(552.8, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 559.2), (549.6, 0.0, 559.2)]],
    "ceiling": [[(556.0, 548.8, 0.0), (556.0, 548.8, 559.2), (0.0, 548.8, 559.2),
                 (0.0, 548.8, 0.0)]],
    "back_wall": [[(549.6, 0.0, 559.2), (0.0, 0.0, 559.2), (0.0, 548.8, 559.2),
                   (556.0, 548.8, 559.2)]],
    "green_wall": [[(0.0, 0.0, 559.2), (0.0, 0.0, 0.0), (0.0, 548.8, 0.0),
                    (0.0, 548.8, 559.2)]],
    "red_wall": [[(552.8, 0.0, 0.0), (549.6, 0.0, 559.2), (556.0, 548.8, 559.2),
                  (556.0, 548.8, 0.0)]],
    "short_block": [
        [(130.0, 165.0, 65.0), (82.0, 165.0, 225.0), (240.0, 165.0, 272.0), (290.0, 165.0, 114.0)],
        [(290.0, 0.0, 114.0), (290.0, 165.0, 114.0), (240.0, 165.0, 272.0), (240.0, 0.0, 272.0)],
        [(130.0, 0.0, 65.0), (130.0, 165.0, 65.0), (290.0, 165.0, 114.0), (290.0, 0.0, 114.0)],
        [(82.0, 0.0, 225.0), (82.0, 165.0, 225.0), (130.0, 165.0, 65.0), (130.0, 0.0, 65.0)],
        [(240.0, 0.0, 272.0), (240.0, 165.0, 272.0), (82.0, 165.0, 225.0), (82.0, 0.0, 225.0)],
    ],
    "tall_block": [
        [(423.0, 330.0, 247.0), (265.0, 330.0, 296.0), (314.0, 330.0, 456.0), (472.0, 330.0, 406.0)],
        [(423.0, 0.0, 247.0), (423.0, 330.0, 247.0), (472.0, 330.0, 406.0), (472.0, 0.0, 406.0)],
        [(472.0, 0.0, 406.0), (472.0, 330.0, 406.0), (314.0, 330.0, 456.0), (314.0, 0.0, 456.0)],
        [(314.0, 0.0, 456.0), (314.0, 330.0, 456.0), (265.0, 330.0, 296.0), (265.0, 0.0, 296.0)],
        [(265.0, 0.0, 296.0), (265.0, 330.0, 296.0), (423.0, 330.0, 247.0), (423.0, 0.0, 247.0)],
    ],
}


def main() -> None:
    here = Path(__file__).resolve().parent
    for name, quads in PARTS.items():
        lines = [f"# Cornell box: {name} (Cornell Box Data, mm); written by make_cornell.py"]
        for q in quads:
            lines += [f"v {x:g} {y:g} {z:g}" for x, y, z in q]
        for i in range(len(quads)):
            a, b, c, d = (4 * i + k for k in (1, 2, 3, 4))
            lines += [f"f {a} {b} {c}", f"f {a} {c} {d}"]
        (here / f"{name}.obj").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
