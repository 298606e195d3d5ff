#!/usr/bin/env python3
"""Tabulates the direction rule's per-decision readings printed by decisions.patch (RHIZO_DIAG2=1)
in the channel draft (tests/core/scenes/growth/root_channel_test.cpp.draft): for each decision
the impedance straight on, the mean over the candidates turned towards the channel (+, to the
right) and away from it (-), the spread over all candidates [N/m] and the chosen turn [deg].
Usage: decisions.py LOG (the draft runs the channel world first, then the one without)."""
import re
import sys

rows = []
for line in open(sys.argv[1]):
    if line.startswith('DEC'):
        m = re.search(r'step (\d+) len ([\d.]+) stalled (\d) Fg ([\d.]+) beta ([\d.]+) pick (-?\d+)',
                      line)
        rows.append({'len': float(m.group(2)), 'stalled': int(m.group(3)), 'Fg': float(m.group(4)),
                     'beta': float(m.group(5)), 'pick': int(m.group(6)), 'c': []})
    elif ' ang ' in line and rows:
        m = re.search(r'c(\d+) ang (-?[\d.]+) I ([\d.]+)', line)
        rows[-1]['c'].append((float(m.group(2)), float(m.group(3))))

mean = lambda v: sum(v) / len(v) if v else float('nan')
previous = -1.0
print('run 1 (channel)')
for r in rows:
    if r['len'] == 0.0 and previous > 0.0:
        print('run 2 (no channel)')
    previous = r['len']
    c = r['c']
    impedance = [x[1] for x in c]
    plus = [x[1] for x in c if x[0] > 0.5]
    minus = [x[1] for x in c if x[0] < -0.5]
    pick = c[r['pick']][0] if r['pick'] >= 0 else float('nan')
    print(f"len {r['len'] * 1e3:5.1f} mm stalled {r['stalled']} F_g {r['Fg']:.0f} beta_b {r['beta']:.3f}"
          f" I_straight {c[1][1]:7.1f} mean+ {mean(plus):7.1f} mean- {mean(minus):7.1f}"
          f" spread {max(impedance) - min(impedance):7.1f} pick {pick:5.1f}")
