"""Writes the two crafted 6-channel files from mocapbank_walk.bvh (its first 40 frames).

six_channel_constant.bvh: LeftElbow gets position channels before its rotations, RightKnee
after them, with values that are the same in every frame (a 6-channel export of a rigid
skeleton: the values are the fixed placement, in place of OFFSET on their axes, as Blender
reads them).
six_channel_varying.bvh: the same, but RightKnee's Yposition changes from frame to frame
(not a rigid skeleton: posegeo must refuse it, naming RightKnee and Yposition).

Run from this folder: /usr/bin/python3 make_six_channel.py
"""

SRC = "mocapbank_walk.bvh"
FRAMES = 40
# joint -> (channel line, where the position values go: "before"/"after" the rotations, values)
EDITS = {
    "LeftElbow": ("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation", "before", [1.5, -0.75, 0.25]),
    "RightKnee": ("CHANNELS 6 Zrotation Xrotation Yrotation Xposition Yposition Zposition", "after", [-0.5, 2.0, 0.125]),
}


def build(varying: bool) -> str:
    text = open(SRC, newline="").read().replace("\r\n", "\n")
    head, motion = text.split("MOTION\n", 1)
    out, cols, current, ncol, inserts = [], {}, None, 0, []
    for line in head.split("\n"):
        s = line.strip()
        if s.startswith(("ROOT", "JOINT")):
            current = s.split()[1]
        if s.startswith("CHANNELS"):
            n = int(s.split()[1])
            if current in EDITS:
                chan, where, vals = EDITS[current]
                line = line[: len(line) - len(line.lstrip())] + chan
                inserts.append((ncol if where == "before" else ncol + n, current, vals))
            ncol += n
        out.append(line)
    lines = motion.strip("\n").split("\n")
    rows = [ln.split() for ln in lines[2 : 2 + FRAMES]]
    new_rows = []
    for f, row in enumerate(rows):
        row = list(row)
        for at, joint, vals in sorted(inserts, reverse=True):
            v = list(vals)
            if varying and joint == "RightKnee":
                v[1] = vals[1] + 0.05 * f
            row[at:at] = [repr(x) for x in v]
        new_rows.append(" ".join(row))
    return "\n".join(out) + "MOTION\nFrames: %d\n%s\n" % (len(new_rows), lines[1]) + "\n".join(new_rows) + "\n"


if __name__ == "__main__":
    open("six_channel_constant.bvh", "w").write(build(False))
    open("six_channel_varying.bvh", "w").write(build(True))
