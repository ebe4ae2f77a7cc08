#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Tries to break the error bound: renders every scene in scenes/ from random cameras
(around its default target, 0.5–1.5× its distance) at random ε and sizes with
`irt render --mode interp --verify`, and reports violating runs and the worst ratio of
error to allowed error. A violating scene copy is kept next to this script's output for a
regression test.

Usage: tools/verify_campaign.py [SEED] [VIEWS_PER_SCENE]
"""
import json, os, random, subprocess, sys, glob, math
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IRT = os.path.join(ROOT, 'build/release/app/irt')
OUT = os.path.join(ROOT, 'out/campaign')
os.makedirs(OUT, exist_ok=True)
rng = random.Random(int(sys.argv[1]) if len(sys.argv) > 1 else 1)
scenes = sorted(glob.glob(ROOT + '/scenes/*.json'))
results = []
worst = 0.0
viol = 0
runs = 0
for s in scenes:
    d = json.load(open(s))
    cam = d['camera']
    eye = cam['eye']; tgt = cam['target']
    dist = math.dist(eye, tgt)
    for k in range(int(sys.argv[2]) if len(sys.argv) > 2 else 6):
        d2 = json.loads(json.dumps(d))
        # a random eye around the target, at 0.5–1.5× the distance, looking at a jittered target
        th = rng.uniform(0, 2 * math.pi); ph = rng.uniform(0.05, 1.2)
        r = dist * rng.uniform(0.5, 1.5)
        e = [tgt[0] + r * math.cos(th) * math.cos(ph), tgt[1] + r * math.sin(ph), tgt[2] + r * math.sin(th) * math.cos(ph)]
        t = [tgt[i] + rng.uniform(-0.3, 0.3) * dist for i in range(3)]
        d2['camera'] = dict(cam, eye=e, target=t)
        tmp = os.path.join(os.path.dirname(s), '.campaign_%d.json' % os.getpid())
        json.dump(d2, open(tmp, 'w'))
        eps = rng.choice([0.05, 0.1, 0.2, 0.5])
        size = rng.choice(['96x72', '128x96', '160x120'])
        st = os.path.join(OUT, 'stats_%d.json' % os.getpid())
        p = subprocess.run([IRT, 'render', tmp, '--mode', 'interp', '--epsilon', str(eps), '--verify', '--size', size, '--out', os.path.join(OUT, 'image_%d.png' % os.getpid()), '--stats', st, '-q'], capture_output=True, text=True)
        os.unlink(tmp)
        runs += 1
        if p.returncode not in (0, 3):
            print('ERROR', s, p.stderr[:300]); continue
        f = json.load(open(st))['frames'][0]
        v = f['verify']
        worst = max(worst, float(v['max_ratio']))  # "inf" or "nan" where a pixel is NaN
        if v['violations']:
            viol += 1
            json.dump(d2, open(os.path.join(OUT, 'violation_%d_%s' % (runs, os.path.basename(s))), 'w'))
            print('VIOLATION', s, eps, size, v, flush=True)
print('runs', runs, 'violating runs', viol, 'worst max ratio', worst)
