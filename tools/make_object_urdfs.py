#!/usr/bin/env python3
"""Writes the distractor and constraint-object URDFs (assets/objects/*.urdf).

Every object is a floating body whose root link frame sits at the bottom centre of the object,
z up, x = depth (the approach direction for constraint objects), y = width. Pieces that are
real separate pieces (a mug's handle, a bottle's cap, each notebook of a stack, each carton of
a box wall, each drawer) are their own links on fixed joints, so that segmentation sees them;
everything else is visuals of one link. Collision geometry is a few boxes and cylinders per
object, since physics runs at 240 Hz for every demo. Round visuals use the OBJ meshes written by
tools/make_object_meshes.cc (meshes/*.obj).

Usage: tools/make_object_urdfs.py [output folder]   (default: assets/objects)
Deterministic: the same script writes the same bytes.
"""
import math
import os
import sys

COLOURS = {
    "red": (0.80, 0.12, 0.10),
    "blue": (0.15, 0.30, 0.80),
    "green": (0.15, 0.60, 0.20),
    "yellow": (0.92, 0.78, 0.12),
    "orange": (0.95, 0.50, 0.10),
    "purple": (0.50, 0.20, 0.65),
    "teal": (0.10, 0.55, 0.55),
    "white": (0.92, 0.92, 0.90),
    "brown": (0.55, 0.38, 0.22),
    "cardboard": (0.72, 0.55, 0.35),
    "dark": (0.15, 0.15, 0.15),
    "grey": (0.55, 0.55, 0.58),
    "paper": (0.96, 0.95, 0.90),
    "wood": (0.62, 0.45, 0.28),
    "tape": (0.85, 0.75, 0.55),
    "metal": (0.75, 0.76, 0.78),
    "lime": (0.60, 0.80, 0.20),
    "pear": (0.78, 0.80, 0.25),
}


def f(v):
    return ("%.5f" % v).rstrip("0").rstrip(".") if abs(v) > 1e-12 else "0"


def vec(v):
    return " ".join(f(x) for x in v)


def origin(xyz=(0, 0, 0), rpy=(0, 0, 0)):
    if all(abs(x) < 1e-12 for x in rpy):
        return '<origin xyz="%s"/>' % vec(xyz)
    return '<origin xyz="%s" rpy="%s"/>' % (vec(xyz), vec(rpy))


def box(size):
    return '<box size="%s"/>' % vec(size)


def cyl(radius, length):
    return '<cylinder radius="%s" length="%s"/>' % (f(radius), f(length))


def sphere(radius):
    return '<sphere radius="%s"/>' % f(radius)


def mesh(name):
    return '<mesh filename="meshes/%s.obj"/>' % name


def box_inertia(m, sx, sy, sz):
    return (m * (sy * sy + sz * sz) / 12, m * (sx * sx + sz * sz) / 12, m * (sx * sx + sy * sy) / 12)


def cyl_inertia(m, r, h):
    i = m * (3 * r * r + h * h) / 12
    return (i, i, m * r * r / 2)


class Link:
    def __init__(self, name, mass, com, inertia):
        self.name = name
        self.mass = mass
        self.com = com
        self.inertia = inertia
        self.visuals = []
        self.collisions = []

    def visual(self, geometry, material, xyz=(0, 0, 0), rpy=(0, 0, 0)):
        self.visuals.append((geometry, material, xyz, rpy))
        return self

    def collision(self, geometry, xyz=(0, 0, 0), rpy=(0, 0, 0)):
        self.collisions.append((geometry, xyz, rpy))
        return self

    def both(self, geometry, material, xyz=(0, 0, 0), rpy=(0, 0, 0)):
        self.visual(geometry, material, xyz, rpy)
        return self.collision(geometry, xyz, rpy)

    def text(self):
        ixx, iyy, izz = self.inertia
        lines = ['  <link name="%s">' % self.name,
                 '    <inertial>%s<mass value="%s"/><inertia ixx="%s" ixy="0" ixz="0" iyy="%s" '
                 'iyz="0" izz="%s"/></inertial>' % (origin(self.com), f(self.mass), "%.3g" % ixx,
                                                    "%.3g" % iyy, "%.3g" % izz)]
        for geometry, material, xyz, rpy in self.visuals:
            lines.append('    <visual>%s<geometry>%s</geometry><material name="%s"/></visual>' %
                         (origin(xyz, rpy), geometry, material))
        for geometry, xyz, rpy in self.collisions:
            lines.append('    <collision>%s<geometry>%s</geometry></collision>' %
                         (origin(xyz, rpy), geometry))
        lines.append("  </link>")
        return "\n".join(lines)


class Robot:
    def __init__(self, name, comment):
        self.name = name
        self.comment = comment
        self.links = []
        self.joints = []
        self.materials = []

    def material(self, name, colour=None):
        if name not in [m for m, _ in self.materials]:
            self.materials.append((name, colour if colour else COLOURS[name]))
        return name

    def link(self, *args):
        link = Link(*args)
        self.links.append(link)
        return link

    def fixed(self, parent, child, xyz, rpy=(0, 0, 0)):
        self.joints.append('  <joint name="%s_joint" type="fixed"><parent link="%s"/><child '
                           'link="%s"/>%s</joint>' % (child, parent, child, origin(xyz, rpy)))

    def text(self):
        lines = ['<?xml version="1.0"?>',
                 "<!-- Written by tools/make_object_urdfs.py. %s -->" % self.comment,
                 '<robot name="%s">' % self.name]
        for name, (r, g, b) in self.materials:
            lines.append('  <material name="%s"><color rgba="%s %s %s 1"/></material>' %
                         (name, "%.2f" % r, "%.2f" % g, "%.2f" % b))
        lines += [link.text() for link in self.links]
        lines += self.joints
        lines.append("</robot>")
        return "\n".join(lines) + "\n"


# ---- distractors: light (0.05-0.5 kg) ----

def mug(colour):
    r = Robot("mug_" + colour, "A mug (r 4 cm, 9.5 cm tall) with its handle as its own link.")
    c = r.material(colour)
    h, rad = 0.095, 0.04
    r.link("body", 0.28, (0, 0, h / 2), cyl_inertia(0.28, rad, h)) \
        .visual(mesh("mug_body"), c) \
        .collision(cyl(rad, h), (0, 0, h / 2))
    r.link("handle", 0.03, (0.012, 0, 0), box_inertia(0.03, 0.025, 0.012, 0.06)) \
        .visual(mesh("mug_handle"), c) \
        .collision(box((0.025, 0.012, 0.06)), (0.012, 0, 0))
    r.fixed("body", "handle", (rad, 0, 0.05))
    return r


def can(colour):
    r = Robot("can_" + colour, "A drinks can (r 3.3 cm, 12 cm tall).")
    c = r.material(colour)
    m = r.material("metal")
    h, rad = 0.12, 0.033
    r.link("body", 0.35, (0, 0, h / 2), cyl_inertia(0.35, rad, h)) \
        .visual(cyl(rad, h - 0.01), c, (0, 0, h / 2)) \
        .visual(cyl(rad * 0.92, 0.01), m, (0, 0, h - 0.005)) \
        .collision(cyl(rad, h), (0, 0, h / 2))
    return r


def cereal_box(colour):
    r = Robot("cereal_box_" + colour, "A cereal box (8 x 16 x 22 cm).")
    c = r.material(colour)
    w = r.material("white")
    sx, sy, sz = 0.08, 0.16, 0.22
    r.link("body", 0.4, (0, 0, sz / 2), box_inertia(0.4, sx, sy, sz)) \
        .both(box((sx, sy, sz)), c, (0, 0, sz / 2)) \
        .visual(box((0.002, 0.11, 0.07)), w, (sx / 2 + 0.001, 0, 0.14))
    return r


def apple(colour):
    r = Robot("apple_" + colour, "An apple (r 4 cm); a flat-bottomed cylinder collides, so it "
              "stands instead of rolling.")
    c = r.material(colour)
    b = r.material("brown")
    r.link("body", 0.2, (0, 0, 0.038), cyl_inertia(0.2, 0.038, 0.076)) \
        .visual(mesh("apple"), c) \
        .visual(cyl(0.003, 0.02), b, (0, 0, 0.08)) \
        .collision(cyl(0.033, 0.076), (0, 0, 0.038))
    return r


def book(colour):
    r = Robot("book_" + colour, "A paperback lying flat (16 x 23 x 3.5 cm).")
    c = r.material(colour)
    p = r.material("paper")
    sx, sy, sz = 0.16, 0.23, 0.035
    r.link("body", 0.5, (0, 0, sz / 2), box_inertia(0.5, sx, sy, sz)) \
        .visual(box((sx, sy, 0.004)), c, (0, 0, 0.002)) \
        .visual(box((sx, sy, 0.004)), c, (0, 0, sz - 0.002)) \
        .visual(box((0.004, sy, sz)), c, (-sx / 2 + 0.002, 0, sz / 2)) \
        .visual(box((sx - 0.01, sy - 0.008, sz - 0.008)), p, (0.001, 0, sz / 2)) \
        .collision(box((sx, sy, sz)), (0, 0, sz / 2))
    return r


def bottle(colour):
    r = Robot("bottle_" + colour, "A bottle (r 3.5 cm, 23 cm tall) with its cap as its own link.")
    c = r.material(colour)
    w = r.material("white")
    r.link("body", 0.4, (0, 0, 0.08), cyl_inertia(0.4, 0.035, 0.2)) \
        .visual(mesh("bottle"), c) \
        .collision(cyl(0.035, 0.15), (0, 0, 0.075)) \
        .collision(cyl(0.016, 0.06), (0, 0, 0.18))
    r.link("cap", 0.01, (0, 0, 0.01), cyl_inertia(0.01, 0.017, 0.02)) \
        .both(cyl(0.017, 0.02), w, (0, 0, 0.01))
    r.fixed("body", "cap", (0, 0, 0.208))
    return r


def bowl(colour):
    r = Robot("bowl_" + colour, "A bowl (r 7.5 cm, 6 cm tall); it collides as a squat cylinder.")
    c = r.material(colour)
    r.link("body", 0.25, (0, 0, 0.02), cyl_inertia(0.25, 0.075, 0.06)) \
        .visual(mesh("bowl"), c) \
        .collision(cyl(0.055, 0.012), (0, 0, 0.006)) \
        .collision(cyl(0.075, 0.03), (0, 0, 0.045))
    return r


def block_stack():
    r = Robot("block_stack", "Three toy blocks (5 cm) stacked, each its own link.")
    s = 0.05
    names = ["red", "green", "blue"]
    parent = None
    for i, colour in enumerate(names):
        c = r.material(colour)
        link = "block_%d" % i
        r.link(link, 0.06, (0, 0, s / 2), box_inertia(0.06, s, s, s)).both(box((s, s, s)), c,
                                                                            (0, 0, s / 2))
        if parent:
            r.fixed(parent, link, (0.004 * (1 if i == 1 else -1), 0.003, s), (0, 0, 0.35 * i))
        parent = link
    return r


def pear(colour):
    r = Robot("pear_" + colour, "A pear (r 3.5 cm, 10 cm tall); a flat-bottomed cylinder "
              "collides.")
    c = r.material(colour, COLOURS["pear"] if colour == "yellow" else None)
    b = r.material("brown")
    r.link("body", 0.18, (0, 0, 0.04), cyl_inertia(0.18, 0.034, 0.09)) \
        .visual(mesh("pear"), c) \
        .visual(cyl(0.0025, 0.02), b, (0, 0, 0.105)) \
        .collision(cyl(0.03, 0.09), (0, 0, 0.045))
    return r


def jar(colour):
    r = Robot("jar_" + colour, "A jar (r 4.5 cm, 12 cm tall) with its lid as its own link.")
    c = r.material(colour)
    lid = r.material("metal")
    r.link("body", 0.4, (0, 0, 0.05), cyl_inertia(0.4, 0.045, 0.1)) \
        .both(cyl(0.045, 0.1), c, (0, 0, 0.05))
    r.link("lid", 0.03, (0, 0, 0.01), cyl_inertia(0.03, 0.047, 0.02)) \
        .both(cyl(0.047, 0.02), lid, (0, 0, 0.01))
    r.fixed("body", "lid", (0, 0, 0.1))
    return r


def milk_carton(colour):
    r = Robot("milk_carton_" + colour, "A gable-topped milk carton (7 x 7 x 21 cm).")
    c = r.material(colour)
    b = r.material("blue")
    s, h = 0.07, 0.17
    roof = s / math.sqrt(2)
    r.link("body", 0.35, (0, 0, h / 2), box_inertia(0.35, s, s, h)) \
        .both(box((s, s, h)), c, (0, 0, h / 2)) \
        .visual(box((s * 0.999, roof, roof)), c, (0, 0, h), (math.pi / 4, 0, 0)) \
        .visual(box((0.002, s * 0.8, 0.05)), b, (s / 2 + 0.001, 0, 0.09)) \
        .visual(box((s * 0.999, 0.006, 0.035)), c, (0, 0, h + s / 2 + 0.0)) \
        .collision(box((s * 0.999, roof, roof)), (0, 0, h), (math.pi / 4, 0, 0))
    return r


# ---- constraint objects: heavy (5-10 kg), wide based, 0.12-0.39 m tall ----

def notebooks():
    r = Robot("notebooks", "A stack of five notebooks (18 x 25 cm, 12 cm high, 5 kg); each "
              "notebook its own link.")
    sx, sy, sz = 0.18, 0.25, 0.024
    colours = [("nb_red", (0.75, 0.2, 0.15)), ("nb_blue", (0.2, 0.35, 0.7)),
               ("nb_green", (0.2, 0.55, 0.3)), ("nb_yellow", (0.85, 0.7, 0.2)),
               ("nb_grey", (0.45, 0.45, 0.5))]
    p = r.material("paper")
    d = r.material("dark")
    # No yaw between notebooks: Bullet keeps a rotated fixed-link stack awake (4x the cost).
    yaws = [0.0, 0.0, 0.0, 0.0, 0.0]
    for i, (name, rgb) in enumerate(colours):
        c = r.material(name, rgb)
        link = "notebook_%d" % i
        r.link(link, 1.0, (0, 0, sz / 2), box_inertia(1.0, sx, sy, sz)) \
            .visual(box((sx, sy, 0.003)), c, (0, 0, 0.0015)) \
            .visual(box((sx, sy, 0.003)), c, (0, 0, sz - 0.0015)) \
            .visual(box((sx - 0.008, sy - 0.006, sz - 0.006)), p, (0.002, 0, sz / 2)) \
            .visual(box((0.008, sy, sz)), d, (-sx / 2 + 0.004, 0, sz / 2)) \
            .collision(box((sx, sy, sz)), (0, 0, sz / 2))
        if i > 0:
            r.fixed("notebook_%d" % (i - 1), link, (0.004 * ((i % 3) - 1), 0.003 * ((i % 2) * 2 - 1), sz),
                    (0, 0, yaws[i] - yaws[i - 1]))
    return r


def drawer_cabinet():
    r = Robot("drawer_cabinet", "A low drawer cabinet (20 x 36 x 20 cm, 8 kg): the carcass and "
              "two drawers, each drawer its own link (fixed: it does not open).")
    w = r.material("wood")
    fr = r.material("white")
    m = r.material("metal")
    sx, sy, sz = 0.20, 0.36, 0.20
    body = r.link("body", 7.0, (0, 0, sz / 2), box_inertia(7.0, sx, sy, sz))
    body.visual(box((sx, sy, 0.015)), w, (0, 0, sz - 0.0075))  # top
    body.visual(box((sx, 0.015, sz - 0.015)), w, (0, sy / 2 - 0.0075, (sz - 0.015) / 2))
    body.visual(box((sx, 0.015, sz - 0.015)), w, (0, -sy / 2 + 0.0075, (sz - 0.015) / 2))
    body.visual(box((0.015, sy - 0.03, sz - 0.015)), w, (-sx / 2 + 0.0075, 0, (sz - 0.015) / 2))
    body.visual(box((sx - 0.015, sy - 0.03, 0.015)), w, (0.0075, 0, 0.0075))  # bottom
    body.visual(box((sx - 0.015, sy - 0.03, 0.01)), w, (0.0075, 0, 0.098))  # divider
    body.collision(box((sx, sy, sz)), (0, 0, sz / 2))
    fh = 0.085
    for i, z in enumerate([0.015 + fh / 2 + 0.002, 0.103 + fh / 2 + 0.002]):
        link = "drawer_%d" % i
        r.link(link, 0.5, (0, 0, 0), box_inertia(0.5, 0.012, sy - 0.034, fh)) \
            .both(box((0.012, sy - 0.034, fh)), fr) \
            .visual(box((0.012, 0.08, 0.014)), m, (0.012, 0, 0))
        r.fixed("body", link, (sx / 2 + 0.006 - 0.012, 0, z))
    return r


def add_cartons(r, rows, columns, sz, mass):
    """Cartons (16 x 22 cm, sz high, mass kg each) in `rows` rows of 1 or 2, each its own link."""
    c = r.material("cardboard")
    t = r.material("tape")
    sx, sy = 0.16, 0.22
    # Link frames all sit at the root (bottom centre of the wall); each carton's geometry is
    # offset to its cell, so the root frame stays at the wall's bottom centre.
    sides = (-1, 1) if columns == 2 else (0,)
    cells = [(side, row) for row in range(rows) for side in sides]
    for i, (side, row) in enumerate(cells):
        link = "carton_%d" % i
        centre = (0.003 * (row % 2), side * sy / 2, row * sz + sz / 2)
        r.link(link, mass, centre, box_inertia(mass, sx, sy, sz)) \
            .both(box((sx, sy - 0.002, sz - 0.001)), c, centre) \
            .visual(box((sx + 0.002, 0.05, 0.003)), t,
                    (centre[0], centre[1], centre[2] + sz / 2 - 0.0005))
        if i > 0:
            r.fixed("carton_0", link, (0, 0, 0))


def box_wall(rows=2):
    name = "box_wall" if rows == 2 else "box_wall_tall"
    r = Robot(name, "A wall of %d cartons, two wide and %d high (16 x 44 x %d cm, %d kg); each "
              "carton its own link." % (2 * rows, rows, round(100 * 0.13 * rows), 3 * rows))
    add_cartons(r, rows, 2, 0.13, 1.5)
    return r


def carton_stack():
    # Narrow: it fits on a path between objects where the walls and shelves are too wide.
    r = Robot("carton_stack", "A stack of 3 cartons, one wide (16 x 22 x 36 cm, 6 kg); each "
              "carton its own link.")
    add_cartons(r, 3, 1, 0.12, 2.0)
    return r


def shelf():
    r = Robot("shelf", "A low bookshelf (18 x 40 x 30 cm, 7 kg) with a back panel, a middle "
              "board and two books, each book its own link.")
    w = r.material("wood")
    sx, sy, sz, t = 0.18, 0.40, 0.30, 0.018
    frame = r.link("frame", 7.0, (0, 0, sz / 2), box_inertia(7.0, sx, sy, sz))
    parts = [
        ((sx, t, sz), (0, sy / 2 - t / 2, sz / 2)),
        ((sx, t, sz), (0, -sy / 2 + t / 2, sz / 2)),
        ((sx, sy - 2 * t, t), (0, 0, t / 2)),
        ((sx, sy - 2 * t, t), (0, 0, sz - t / 2)),
        ((sx, sy - 2 * t, t), (0, 0, sz / 2)),
        ((t, sy - 2 * t, sz - 2 * t), (-sx / 2 + t / 2, 0, sz / 2)),
    ]
    for size, xyz in parts:
        frame.both(box(size), w, xyz)
    books = [("book_0", "green", (0.14, 0.04, 0.11), (0.0, -0.08, t + 0.055)),
             ("book_1", "red", (0.13, 0.05, 0.1), (0.0, 0.1, sz / 2 + t / 2 + 0.05))]
    for name, colour, size, xyz in books:
        c = r.material(colour)
        r.link(name, 0.3, (0, 0, 0), box_inertia(0.3, *size)).both(box(size), c)
        r.fixed("frame", name, xyz)
    return r


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "assets", "objects")
    os.makedirs(out, exist_ok=True)
    robots = [mug("red"), mug("blue"), can("green"), can("red"), cereal_box("orange"),
              apple("red"), apple("green"), book("purple"),
              bottle("green"), bottle("blue"), bowl("yellow"), block_stack(), pear("yellow"),
              jar("teal"), milk_carton("white"),
              notebooks(), drawer_cabinet(), box_wall(), box_wall(3), shelf(), carton_stack()]
    for robot in robots:
        with open(os.path.join(out, robot.name + ".urdf"), "w") as file:
            file.write(robot.text())
    print("wrote %d URDFs to %s" % (len(robots), out))


if __name__ == "__main__":
    main()
