"""Decks of a simply supported plate and its two halves, as Nastran users write them.

0.8 m x 0.4 m aluminium plate, 2 mm, 16 x 8 CQUAD4 + PSHELL, coupled mass; every grid PS=126
(plate bending only), SPC1 3 on the outer edges (case control SPC = 1). The halves x <= 0.4 and
x >= 0.4 carry ASET1 345 at the shared line's inner grids and ASET1 45 at its two ends (their w
is on the supported edge). Synthetic: written by this script for the Craig-Bampton checks.

usage: plate_decks.py FOLDER [ASET_COMPONENTS_OF_THE_RIGHT_HALF]
"""
import sys

NX, NY, A, B = 16, 8, 0.8, 0.4


def gid(i, j):
    return 1 + i + (NX + 1) * j


def deck(i0, i1, path, aset="345"):
    s = "SOL 103\nCEND\nSPC = 1\nBEGIN BULK\nPARAM,COUPMASS,1\nMAT1,1,7.0E10,,0.3,2700.\nPSHELL,1,1,0.002,1,,1\n"
    for j in range(NY + 1):
        for i in range(i0, i1 + 1):
            s += "GRID,%d,,%.6f,%.6f,0.,,126\n" % (gid(i, j), A * i / NX, B * j / NY)
    for j in range(NY):
        for i in range(i0, i1):
            s += "CQUAD4,%d,1,%d,%d,%d,%d\n" % (gid(i, j), gid(i, j), gid(i + 1, j), gid(i + 1, j + 1), gid(i, j + 1))
    for j in range(NY + 1):
        for i in range(i0, i1 + 1):
            if i in (0, NX) or j in (0, NY):
                s += "SPC1,1,3,%d\n" % gid(i, j)
    if aset:
        line = NX // 2
        s += "ASET1,%s,%s\n" % (aset, ",".join(str(gid(line, j)) for j in range(1, NY)))
        s += "ASET1,%s,%d,%d\n" % (aset.replace("3", ""), gid(line, 0), gid(line, NY))
    open(path, "w").write(s + "ENDDATA\n")


folder = sys.argv[1]
deck(0, NX, folder + "/plate.bdf", aset="")
deck(0, NX // 2, folder + "/left.bdf")
deck(NX // 2, NX, folder + "/right.bdf", sys.argv[2] if len(sys.argv) > 2 else "345")
