#!/usr/bin/python3
"""Writes the bad-input corpus of tests/data/bad/ and its EXPECTED.tsv.

Every case is a small edit of the hand-written ../mini.asf, ../mini.amc and
../mini.bvh, so each file shows one fault. Big cases (10^6-character lines, a
10,000-bone chain) are stored gzipped; the readers inflate by magic bytes.
Run it from anywhere: `tests/data/bad/generate.py`; the outputs are committed.

EXPECTED.tsv columns: file, kind (asf|amc|bvh), asf (for amc: the skeleton,
relative to this folder), exit_code (3 = bad input, 0 = must load), message
(the exact text after "FILE:LINE: "), line.
"""
import gzip
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.dirname(HERE)
ASF = open(os.path.join(DATA, 'mini.asf')).read()
AMC = open(os.path.join(DATA, 'mini.amc')).read()
BVH = open(os.path.join(DATA, 'mini.bvh')).read()
rows = []


def line_of(text, marker, nth=1):
    """1-based line of the nth line containing marker."""
    seen = 0
    for i, l in enumerate(text.split('\n'), 1):
        if marker in l:
            seen += 1
            if seen == nth:
                return i
    raise KeyError(marker)


def last_line(text):
    n = text.count('\n')
    return n if text.endswith('\n') else n + 1


def put(name, data, kind, code, message, line, asf='', raw=False):
    mode = 'wb'
    if isinstance(data, str):
        data = data.encode()
    if name.endswith('.gz') and not raw:
        data = gzip.compress(data, 9, mtime=0)
    with open(os.path.join(HERE, name), mode) as f:
        f.write(data)
    rows.append((name, kind, asf, str(code), message, str(line)))


def sub(text, old, new, count=1):
    assert old in text, old
    return text.replace(old, new, count)


# ---------------------------------------------------------------- ASF
put('empty.asf', '', 'asf', 3, 'empty file', 1)
put('blank.asf', '\r\n  \n\t\n', 'asf', 3, 'empty file', 1)
put('binary.asf', b'\x7fELF\x02\x01\x01\x00' + bytes(range(256)) * 4, 'asf', 3, 'not a text file (byte 0x02)', 1)
cut = ASF[:ASF.index('length 1.5') + len('length 1.')]
put('truncated.asf', cut, 'asf', 3, "unexpected end of file: bone block begun at line 37 has no 'end'", last_line(cut))
t = ASF[:ASF.index(':bonedata')] + ASF[ASF.index(':hierarchy'):]
put('no_bonedata.asf', t, 'asf', 3, 'missing :bonedata section', last_line(t))
t = ASF[:ASF.index(':hierarchy')]
put('no_hierarchy.asf', t, 'asf', 3, 'missing :hierarchy section', last_line(t))
t = sub(sub(ASF, '    root a c\n', '    root a\n'), '    d e\n', '    d e\n    e c\n')
put('cycle.asf', t, 'asf', 3, "hierarchy has a cycle through 'c' and 'e'", line_of(t, '    e c'))
t = sub(ASF, '    d e\n', '')
put('orphan.asf', t, 'asf', 3, "bone 'e' has no parent in :hierarchy", 53)
t = sub(ASF, 'name e', 'name b')
put('duplicate.asf', t, 'asf', 3, "duplicate bone 'b'", line_of(t, 'name b', 2))
t = sub(ASF, '    a b\n', '    a b\n    c b\n')
put('two_parents.asf', t, 'asf', 3, "bone 'b' already has a parent (line %d)" % line_of(t, '    a b'),
    line_of(t, '    c b'))
t = sub(ASF, '    c d\n', '    c d z\n')
put('unknown_in_hierarchy.asf', t, 'asf', 3, "unknown bone 'z' in :hierarchy", line_of(t, 'c d z'))
t = sub(ASF, 'length 3', 'length nan')
put('nan.asf', t, 'asf', 3, "length: not a finite number: 'nan'", line_of(t, 'length nan'))
t = sub(ASF, 'direction 0 0 1', 'direction 0 inf 1')
put('inf.asf', t, 'asf', 3, "direction: not a finite number: 'inf'", line_of(t, 'direction 0 inf 1'))
t = sub(ASF, 'length 3', 'length 3.0x')
put('not_a_number.asf', t, 'asf', 3, "length: not a number: '3.0x'", line_of(t, 'length 3.0x'))
t = sub(ASF, 'length 3', 'length 1e400')
put('huge_number.asf', t, 'asf', 3, "length: number out of range: '1e400'", line_of(t, 'length 1e400'))
t = sub(ASF, 'dof rz rx', 'dof rz tx')
put('translation_dof.asf', t, 'asf', 3,
    "dof 'tx' is not supported (posegeo reads only the rotational dofs rx ry rz)", line_of(t, 'dof rz tx'))
t = sub(ASF, 'axis 10 20 30 ZYX', 'axis 10 20 30 ZZY')
put('bad_axis_order.asf', t, 'asf', 3, "bad Euler axis order 'ZZY' (expected three of X, Y, Z, like XYZ)",
    line_of(t, 'ZZY'))
t = sub(ASF, '           (-60.0 70.0)\n', '')
put('limit_count.asf', t, 'asf', 3, "bone 'a' has 2 limits for 3 dofs", line_of(t, '  end'))
t = sub(ASF, 'direction 1 0 0', 'direction 1 0 0 ' + '0 ' * 500000)
put('long_line.asf.gz', t, 'asf', 3, "unexpected '0' after direction", line_of(t, 'direction 1 0 0'))
t = sub(ASF, '     length 2\n', '')
put('no_length.asf', t, 'asf', 3, "bone 'a' has no length", line_of(t, '  end'))
t = sub(ASF, ':hierarchy\n  begin\n', ':hierarchy\n')
put('hierarchy_no_begin.asf', t, 'asf', 3, "expected 'begin' after :hierarchy, found 'root'", line_of(t, 'root a c'))
t = ASF[:ASF.rindex('  end')]
put('hierarchy_no_end.asf', t, 'asf', 3, "unexpected end of file: :hierarchy has no 'end'", last_line(t))
# Names an AMC line could not hold: a leading digit is a frame number, ':' a keyword.
t = sub(sub(ASF, 'name b', 'name 1b'), '    a b\n', '    a 1b\n')
put('digit_bone.asf', t, 'asf', 3, "bone name '1b' starts with '1': an AMC line starting so is a frame number, "
    "comment or keyword, not a bone", line_of(t, 'name 1b'))
t = sub(sub(ASF, 'name b', 'name :b'), '    a b\n', '    a :b\n')
put('colon_bone.asf', t, 'asf', 3, "bone name ':b' starts with ':': an AMC line starting so is a frame number, "
    "comment or keyword, not a bone", line_of(t, 'name :b'))
# Valid: old Mac line ends (CR only) read like LF.
put('cr_only.asf', ASF.replace('\n', '\r'), 'asf', 0, '', 0)
# Valid: no final newline, a 10^6-character comment line, a 10,000-bone chain.
put('ends_mid_line.asf', ASF.rstrip('\n'), 'asf', 0, '', 0)
put('long_comment.asf.gz', '#' + 'x' * 1000000 + '\n' + ASF, 'asf', 0, '', 0)
chain = [':units\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n:bonedata\n']
for i in range(10000):
    chain.append('begin\nname b%d\ndirection 0 1 0\nlength 0.01\naxis 0 0 1 XYZ\ndof rx ry\nend\n' % i)
chain.append(':hierarchy\n  begin\n    root b0\n')
chain += ['b%d b%d\n' % (i - 1, i) for i in range(1, 10000)]
chain.append('  end\n')
put('deep_chain.asf.gz', ''.join(chain), 'asf', 0, '', 0)

# ---------------------------------------------------------------- AMC
A = '../mini.asf'
put('empty.amc', '', 'amc', 3, 'empty file', 1, A)
put('binary.amc', bytes([0x42, 0x5a, 0x68, 0x39, 0x31, 0x41, 0x59, 0x26, 0x53, 0x59, 0x00]) + bytes(range(255, 0, -1)),
    'amc', 3, 'not a text file (byte 0x00)', 1, A)
cut = AMC[:AMC.index('a -90 90 180') + len('a -90 90')]
put('truncated_mid_line.amc', cut, 'amc', 3, "'a' has 2 values, expected 3", last_line(cut), A)
cut = AMC[:AMC.index('a -90 90 180') + len('a -90 90 180\n')]
put('truncated_last_frame.amc', cut, 'amc', 3, "frame 3 has no line for 'root'",
    [i for i, l in enumerate(cut.split('\n'), 1) if l == '3'][0], A)
t = sub(AMC, 'c 90\n', 'c 90\nzz 1 2 3\n')
put('unknown_bone.amc', t, 'amc', 3, "unknown bone 'zz' (not in the skeleton)", line_of(t, 'zz 1 2 3'), A)
t = sub(AMC, 'b 45 -5', 'b 45 -5 7')
put('wrong_count.amc', t, 'amc', 3, "'b' has 3 values, expected 2", line_of(t, 'b 45 -5 7'), A)
t = sub(AMC, 'root 0.5 1.5 -2.5 30 20 10', 'root 0.5 1.5 -2.5')
put('root_count.amc', t, 'amc', 3, "'root' has 3 values, expected 6", line_of(t, 'root 0.5'), A)
t = sub(AMC, 'c 90', 'c abc')
put('not_a_number.amc', t, 'amc', 3, "not a number: 'abc'", line_of(t, 'c abc'), A)
t = sub(AMC, 'c 90', 'c 9O')
put('letter_o.amc', t, 'amc', 3, "not a number: '9O'", line_of(t, 'c 9O'), A)
t = sub(AMC, 'e 1 2 3', 'e nan 2 3')
put('nan.amc', t, 'amc', 3, "not a finite number: 'nan'", line_of(t, 'e nan'), A)
t = sub(AMC, 'a 10 -20 30', 'a 10 -inf 30')
put('inf.amc', t, 'amc', 3, "not a finite number: '-inf'", line_of(t, '-inf'), A)
t = sub(AMC, 'c 90', 'c 1e400')
put('huge_number.amc', t, 'amc', 3, "number out of range: '1e400'", line_of(t, '1e400'), A)
t = sub(AMC, '\n3\n', '\n2\n')
put('frame_repeats.amc', t, 'amc', 3, 'frame number 2 repeats', [i for i, l in enumerate(t.split('\n'), 1) if l == '2'][1], A)
t = sub(AMC, '\n3\n', '\n1\n')
put('frame_backwards.amc', t, 'amc', 3, 'frame number 1 goes backwards (after 2)',
    [i for i, l in enumerate(t.split('\n'), 1) if l == '1'][1], A)
t = sub(AMC, '\n2\n', '\n5\n')
put('frame_skips.amc', t, 'amc', 3, 'frame number 5 skips frames (expected 2)',
    [i for i, l in enumerate(t.split('\n'), 1) if l == '5'][0], A)
t = sub(AMC, 'c -45\n', '')
put('missing_bone.amc', t, 'amc', 3, "frame 2 has no line for 'c'", [i for i, l in enumerate(t.split('\n'), 1) if l == '2'][0], A)
t = sub(AMC, 'b 45 -5\n', 'b 45 -5\nb 1 1\n')
put('bone_twice.amc', t, 'amc', 3, "'b' appears twice in frame 1", line_of(t, 'b 1 1'), A)
t = sub(AMC, '1\nroot', 'a 1 2 3\n1\nroot')
put('bone_before_frame.amc', t, 'amc', 3, "line for 'a' before the first frame number", line_of(t, 'a 1 2 3'), A)
t = sub(AMC, '\n2\n', '\n2 x\n')
put('bad_frame_line.amc', t, 'amc', 3, "a frame number line holds only the number, found 'x' after it",
    line_of(t, '2 x'), A)
t = sub(AMC, 'c 90', 'c ' + '1 ' * 500000)
put('long_line.amc.gz', t, 'amc', 3, "'c' has 500000 values, expected 1", line_of(t, 'c 1 1'), A)
put('cr_only.amc', AMC.replace('\n', '\r'), 'amc', 0, '', 0, A)
# A gzip whose size field claims 4 GiB: trusted only up to 16 times the file, then refused by zlib.
lying = gzip.compress(AMC.encode(), 9, mtime=0)
put('lying_size.amc.gz', lying[:-4] + struct.pack('<I', 0xfffffff0), 'amc', 3,
    'corrupt gzip data: incorrect length check', 0, A, raw=True)
put('zero_frames.amc', ':FULLY-SPECIFIED\n:DEGREES\n', 'amc', 0, '', 0, A)
put('ends_mid_line.amc', AMC.rstrip('\n'), 'amc', 0, '', 0, A)
put('long_comment.amc.gz', '#' + 'y' * 1000000 + '\n' + AMC, 'amc', 0, '', 0, A)
put('header_only_comments.amc', '# nothing but comments\n#\n', 'amc', 0, '', 0, A)

# ---------------------------------------------------------------- BVH
put('empty.bvh', '', 'bvh', 3, 'empty file', 1)
put('binary.bvh', b'\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR', 'bvh', 3, 'not a text file (byte 0x1a)', 2)
t = sub(BVH, '\t}\n}\nMOTION', '\t}\nMOTION')
put('missing_brace.bvh', t, 'bvh', 3, "MOTION before the '}' of 'hips' (opened at line 3)", line_of(t, 'MOTION'))
t = sub(BVH, '\t}\n}\nMOTION', '\t}\n}\n}\nMOTION')
put('extra_brace.bvh', t, 'bvh', 3, "unexpected '}' (no joint is open)", line_of(t, 'MOTION') - 1)
t = sub(BVH, 'CHANNELS 3 Xrotation Yrotation Zrotation', 'CHANNELS 3 Xrotation Yrotation')
put('channel_count.bvh', t, 'bvh', 3, "CHANNELS says 3 but lists 2 channel names (then 'End')",
    line_of(t, 'CHANNELS 3 Xrotation'))
t = sub(BVH, 'CHANNELS 2 Zrotation Xposition', 'CHANNELS 1 Zrotation Xposition')
put('channel_count_more.bvh', t, 'bvh', 3, 'CHANNELS says 1 but lists more channel names',
    line_of(t, 'CHANNELS 1'))
t = sub(BVH, '0 0 0 0 0 0 0 0 0 0 0\n', '0 0 0 0 0 0 0 0 0 0\n')
put('value_count.bvh', t, 'bvh', 3, 'frame line has 10 values, expected 11 (the CHANNELS)', line_of(t, 'Frame Time') + 1)
t = sub(BVH, 'Frames: 2', 'Frames: 3')
put('too_few_frames.bvh', t, 'bvh', 3, 'file ends after 2 of 3 frames', last_line(t))
t = sub(BVH, 'Frames: 2', 'Frames: 1')
put('too_many_frames.bvh', t, 'bvh', 3, "more frame lines than 'Frames: 1'", last_line(t))
t = sub(BVH, '10 20 30 90', '10 nan 30 90')
put('nan.bvh', t, 'bvh', 3, "not a finite number: 'nan'", last_line(t))
t = sub(BVH, '10 20 30 90', '10 1e400 30 90')
put('huge_number.bvh', t, 'bvh', 3, "number out of range: '1e400'", last_line(t))
cut = BVH[:BVH.index('OFFSET 0 2 0') + 8]
put('truncated.bvh', cut, 'bvh', 3, 'unexpected end of file: expected a number for OFFSET', last_line(cut))
cut = BVH[:BVH.index('JOINT leg')]
put('truncated_hierarchy.bvh', cut, 'bvh', 3, "unexpected end of file: missing '}' for 'hips' (opened at line 3)",
    last_line(cut))
# Frame Time: within the one frame-rate range (1e-3 .. 1e6 Hz, limits.hpp).
t = sub(BVH, 'Frame Time: 0.04', 'Frame Time: 4.9e-324')
put('frame_time_denormal.bvh', t, 'bvh', 3,
    "Frame Time 5e-324 s is not a frame rate posegeo accepts (between 1e-06 and 1000 s)", line_of(t, 'Frame Time'))
t = sub(BVH, 'Frame Time: 0.04', 'Frame Time: 86400')
put('frame_time_day.bvh', t, 'bvh', 3,
    "Frame Time 86400 s is not a frame rate posegeo accepts (between 1e-06 and 1000 s)", line_of(t, 'Frame Time'))
put('cr_only.bvh', BVH.replace('90 90 0.5', '90 90 0').replace('\n', '\r'), 'bvh', 0, '', 0)
t = 'HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 5\nFrame Time: 0.1\n'
put('no_channels_frames.bvh', t, 'bvh', 3, "a BVH without channels cannot hold frames ('Frames: 5')", 7)
put('zero_frames.bvh', BVH[:BVH.index('Frames:')] + 'Frames: 0\nFrame Time: 0.1\n', 'bvh', 0, '', 0)
# (mini.bvh's leg has a varying Xposition, which no rigid model holds: here it is constant.)
put('ends_mid_line.bvh', BVH.replace('90 90 0.5', '90 90 0').rstrip('\n'), 'bvh', 0, '', 0)
deep = ['HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n']
deep += ['JOINT j%d\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n' % i for i in range(10000)]
deep.append('End Site\n{\nOFFSET 0 1 0\n}\n' + '}\n' * 10001)
deep.append('MOTION\nFrames: 1\nFrame Time: 0.01\n' + '0 ' * 10003 + '\n')
put('deep_chain.bvh.gz', ''.join(deep), 'bvh', 0, '', 0)

# Binary bytes are refused as they arrive, not after the whole read: a gzip whose
# text turns into 16 MiB of NULs (as /dev/zero would go on for ever) stops at the first.
put('zeros_in_gzip.bvh.gz', BVH.encode() + bytes(16 << 20), 'bvh', 3, 'not a text file (byte 0x00)',
    BVH.count('\n') + 1)
put('zeros_after_text.amc', AMC.encode() + bytes(4096), 'amc', 3, 'not a text file (byte 0x00)',
    AMC.count('\n') + 1, A)

with open(os.path.join(HERE, 'EXPECTED.tsv'), 'w') as f:
    f.write('file\tkind\tasf\texit_code\tmessage\tline\n')
    for r in rows:
        f.write('\t'.join(r) + '\n')
print(len(rows), 'cases')
