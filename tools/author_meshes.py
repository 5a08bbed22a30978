#!/usr/bin/env python3
"""Author the robot's STL parts to the paper's dimensions (Takei et al., section 2.1, Table 1).

Run from the repository root: `python3 tools/author_meshes.py`. Writes binary STL files into
`assets/`, in millimetres, each in its part's own frame (see `assets/robot.toml`):

- body.stl    body structure (frame + four hip servos), origin at the body centre on the hip axis
              height; hips at (±87.5, ±50.5, 0): 175 mm front-rear, 101 mm left-right.
- part1.stl   thigh bracket: two plates merged into one block (section 3.1), origin on the hip
              axis, hanging along -z to the knee axis at z = -60.
- part2.stl   shank: the knee servo (riding on Part 2, so its mass sits near the knee) and the
              strut down to the force sensor, origin on the knee axis.
- sensor.stl  the toe force sensor between Part 2 and Part 3, origin at the toe-sphere centre.
- part3.stl   the rubber toe tip, an icosphere of radius 8 mm about its centre.
- weight.stl  the cubic balance weight, 22 mm (92 g of brass), origin at its centre.

Hip axis to toe tip with the leg straight: 60 (thigh) + 70 (knee to toe centre) + 8 (toe radius)
= 138 mm, the paper's length.

A file that cannot be written is one `error:` line and exit 1.
"""
import argparse
import math
import os
import struct
import sys

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets")


def box(x0, x1, y0, y1, z0, z1):
    v = [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]
    # vertex index = 4*ix + 2*iy + iz
    quads = [
        (0, 1, 3, 2), (4, 6, 7, 5),  # -x, +x
        (0, 4, 5, 1), (2, 3, 7, 6),  # -y, +y
        (0, 2, 6, 4), (1, 5, 7, 3),  # -z, +z
    ]
    tris = []
    for a, b, c, d in quads:
        tris.append((v[a], v[b], v[c]))
        tris.append((v[a], v[c], v[d]))
    return tris


def icosphere(radius, subdivisions, centre=(0.0, 0.0, 0.0)):
    t = (1.0 + math.sqrt(5.0)) / 2.0
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
             (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]

    def norm(p):
        n = math.sqrt(sum(c * c for c in p))
        return tuple(c / n for c in p)

    verts = [norm(p) for p in verts]
    for _ in range(subdivisions):
        cache = {}

        def mid(i, j):
            key = (min(i, j), max(i, j))
            if key not in cache:
                a, b = verts[i], verts[j]
                verts.append(norm(tuple((a[k] + b[k]) / 2 for k in range(3))))
                cache[key] = len(verts) - 1
            return cache[key]

        new = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = new
    return [tuple(tuple(centre[k] + radius * verts[i][k] for k in range(3)) for i in f) for f in faces]


def write_stl(name, tris):
    path = os.path.join(OUT, name)
    with open(path, "wb") as f:
        f.write(b"quadgait part, mm".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for a, b, c in tris:
            u = [b[k] - a[k] for k in range(3)]
            w = [c[k] - a[k] for k in range(3)]
            n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
            ln = math.sqrt(sum(x * x for x in n)) or 1.0
            f.write(struct.pack("<3f", *(x / ln for x in n)))
            for p in (a, b, c):
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")
    print(f"{path}: {len(tris)} triangles")


def main():
    argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    try:
        write_parts()
    except OSError as e:
        print(f"error: cannot write the parts into {OUT}: {e}", file=sys.stderr)
        sys.exit(1)


def write_parts():
    hip_x, hip_y = 87.5, 50.5
    body = box(-107.5, 107.5, -30.5, 30.5, -20.0, 20.0)  # frame, boards, battery
    for sx in (1, -1):
        for sy in (1, -1):
            # hip servo, 40 x 20 x 38 mm, output shaft on the hip axis
            y0, y1 = sorted((sy * (hip_y - 20.0), sy * hip_y))
            body += box(sx * hip_x - 20.0, sx * hip_x + 20.0, y0, y1, -19.0, 19.0)
    write_stl("body.stl", body)

    thigh = 60.0
    # Part 1: the two thigh plates straddling the knee servo, merged (section 3.1)
    write_stl("part1.stl", box(-11.0, 11.0, -13.0, 13.0, -thigh - 11.0, 11.0))

    shank = 70.0
    # Part 2: knee servo (shaft on the knee axis) and the strut to the sensor
    part2 = box(-10.0, 10.0, -10.0, 10.0, -30.0, 10.0)
    part2 += box(-4.0, 4.0, -4.0, 4.0, -shank + 12.0, -30.0)
    write_stl("part2.stl", part2)

    write_stl("sensor.stl", box(-6.0, 6.0, -6.0, 6.0, 6.0, 12.0))
    write_stl("part3.stl", icosphere(8.0, 2))
    write_stl("weight.stl", box(-11.0, 11.0, -11.0, 11.0, -11.0, 11.0))


if __name__ == "__main__":
    main()
