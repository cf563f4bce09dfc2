# Smooth synthetic odometry (exact stamps every 0.1 s, 600 s) as a CARMEN ODOM log, to
# check the holds on clean data (see the README's holds results):
#   python3 tests/results/holds_smooth_log.py [POSITION_NOISE_M] > /tmp/smooth.clf
#   mrslam holds --log /tmp/smooth.clf --max-horizon 5
# POSITION_NOISE_M (default 0): standard deviation of a Gaussian noise added to x and y.
import math, sys
noise = float(sys.argv[1]) if len(sys.argv) > 1 else 0.0
import random
random.seed(1)
x = y = th = 0.0
t0 = 1000.0
dt = 0.001
out = []
for k in range(0, 600001):
    t = k * dt
    v = 0.5 + 0.3 * math.sin(0.5 * t)
    w = 0.4 * math.sin(0.3 * t) + 0.2 * math.sin(1.1 * t)
    if k % 100 == 0:
        out.append("ODOM %.6f %.6f %.6f 0 0 0 %.6f bag %.6f" % (x + random.gauss(0, noise), y + random.gauss(0, noise), th, t0 + t, t0 + t))
    x += v * math.cos(th) * dt
    y += v * math.sin(th) * dt
    th += w * dt
print("\n".join(out))
