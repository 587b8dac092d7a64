#!/usr/bin/env python3
"""Figures for README.md, read off ab2.csv and rk4.csv (TIME = 0 row skipped)."""
import csv, os
here = os.path.dirname(os.path.abspath(__file__))

def load(name):
    with open(os.path.join(here, name)) as f:
        rows = [l for l in f if not l.startswith('#')]
    data = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(rows)]
    return [r for r in data if r['TIME'] > 0]

runs = {'AB2': load('ab2.csv'), 'RK4': load('rk4.csv')}
print('| figure | AB2 | RK4 |\n|---|---|---|')
pk = {k: max(v, key=lambda r: r['GPPP']) for k, v in runs.items()}
line = lambda name, f: print(f'| {name} | ' + ' | '.join(f(k, v) for k, v in runs.items()) + ' |')
line('rpm at peak GPPP', lambda k, v: f"{pk[k]['RPM']:.0f}")
line('peak GPPP (in)', lambda k, v: f"{pk[k]['GPPP']:.4f}")
line('largest GPRMS (in) [at rpm]', lambda k, v: '%.4f [%.0f]' % max((r['GPRMS'], r['RPM']) for r in v))
line('largest CRBAR (A) [at rpm]', lambda k, v: '%.2f [%.0f]' % max((r['CRBAR'], r['RPM']) for r in v))
line('largest CRU (A) [at rpm]', lambda k, v: '%.2f [%.0f]' % max((r['CRU'], r['RPM']) for r in v))
line('end RPM, rows (excl. TIME 0)', lambda k, v: f"{v[-1]['RPM']:.1f}, {len(v)}")
a, b = runs['AB2'], runs['RK4']
assert len(a) == len(b) and all(abs(x['TIME'] - y['TIME']) < 1e-6 for x, y in zip(a, b))
d = max(((x['GPPP'] - y['GPPP']) / y['GPPP'], x['RPM']) for x, y in zip(a, b))
d = max(((abs(x['GPPP'] - y['GPPP']) / y['GPPP']), x['RPM'], (x['GPPP'] - y['GPPP']) / y['GPPP']) for x, y in zip(a, b))
print(f'\nlargest |GPPP_AB2 - GPPP_RK4| / GPPP_RK4 = {100*d[0]:.1f} % (signed {100*d[2]:+.1f} %) at {d[1]:.0f} rpm')
