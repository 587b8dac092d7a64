#!/usr/bin/env python3
"""Print the README.md table from ab2.csv and rk4.csv (TIME = 0 row skipped)."""
import csv, os
here = os.path.dirname(os.path.abspath(__file__))

def load(name):
    with open(os.path.join(here, name)) as f:
        rows = [l for l in f if not l.startswith('#')]
    data = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(rows)]
    return [r for r in data if r['TIME'] > 0]

runs = {'AB2': load('ab2.csv'), 'RK4': load('rk4.csv')}

def row(name, fmt, col, lo=0.0):
    cells = ['%s [%.0f rpm]' % (fmt % v, rpm) for v, rpm in
             (max((r[col], r['RPM']) for r in d if r['RPM'] >= lo) for d in runs.values())]
    print(f'| {name} | ' + ' | '.join(cells) + ' |')

print('| figure [at rpm] | AB2 (listing) | RK4 |\n|---|---|---|')
row('peak GPPP (in)', '%.4f', 'GPPP')
row('largest GPRMS (in)', '%.4f', 'GPRMS')
row('largest CRBAR (A)', '%.2f', 'CRBAR')
row('largest CRBAR above 350 rpm (A)', '%.2f', 'CRBAR', 350)
row('largest CRU (A)', '%.2f', 'CRU')
row('largest CRU above 350 rpm (A)', '%.2f', 'CRU', 350)
a, b = runs['AB2'], runs['RK4']
assert len(a) == len(b) and all(abs(x['TIME'] - y['TIME']) < 1e-6 for x, y in zip(a, b))
d, rpm, s = max((abs(x['GPPP'] - y['GPPP']) / y['GPPP'], x['RPM'], x['GPPP'] - y['GPPP'])
                for x, y in zip(a, b))
print(f'| largest \\|GPPP AB2 - RK4\\| / GPPP RK4 | {100*d:.1f} % [{rpm:.0f} rpm], '
      f'AB2 {"below" if s < 0 else "above"} RK4 | (reference) |')
print(f'\n{len(a)} print rows per run after TIME 0, final RPM {a[-1]["RPM"]:.1f}')
