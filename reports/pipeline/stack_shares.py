#!/usr/bin/env python3
"""Share of perf samples whose call stack holds each part of the pipeline (callees included).

Usage: perf script -i perf.data | c++filt > STACKS; python3 stack_shares.py STACKS
(perf.data recorded with --call-graph dwarf). Prints a markdown table row per part.
"""
import collections
import sys

if len(sys.argv) != 2:
    sys.exit('usage: stack_shares.py STACKS (the output of perf script | c++filt)')
try:
    stacks = open(sys.argv[1]).read().split('\n\n')
except OSError as e:
    sys.exit(f'stack_shares.py: cannot read {sys.argv[1]}: {e}')
def frames(s):
    out=[]
    for l in s.strip().split('\n')[1:]:
        l=l.strip().split(' ',1)
        if len(l)>1: out.append(l[1])
    return out
parts=[('Ceres solve (ceres::Solver::Solve)','ceres::Solver::Solve'),
('covariance output (poseCovariances)','poseCovariances'),
('marginalization (marginalizeOldest)','marginalizeOldest'),
('tracker workers (TrackerWorker::process)','TrackerWorker::process'),
('  per-feature update (TrackerWorker::update)','TrackerWorker::update'),
('frame verification (verifyOnFrame)','verifyOnFrame'),
('feature manager (FeatureManager::add)','FeatureManager::add'),
('  RANSAC (runRansac)','runRansac'),
('  8-point fits (fundamentalEightPoint)','fundamentalEightPoint'),
('undistortion (undistortToNormalized)','undistortToNormalized'),
('preintPose','preintPose'),
('ATLAS BLAS (ATL_*)','ATL_'),
('OpenBLAS dgemm kernel','dgemm_kernel'),
]
tot=0; c=collections.Counter()
for s in stacks:
    fr=frames(s)
    if not fr: continue
    tot+=1
    for name,key in parts:
        if any(key in f for f in fr): c[name]+=1
print('samples',tot)
for name,key in parts: print('| %s | %.1f %% |'%(name,100.0*c[name]/tot))
