# A log whose ROBOTLASER1 laser_pose was written from another estimate (a corrected,
# map-frame pose) beside the raw odometry as robot_pose, for docs/results/services.md
# ("Odometry from another clock, a laser pose from another estimate"):
#   build/bin/mrslam slam --log ../shared/datasets/intel.clf --config deploy/config/fastslam.pbtxt \
#       --particles 30 --seed 1 --quiet --trajectory CORRECTED.txt
#   python3 docs/experiments/laser_pose_log.py ../shared/datasets/intel.clf CORRECTED.txt OUT.clf [MX MY MTHETA]
# writes OUT.clf: every FLASER line of the log whose stamp CORRECTED.txt has, as ROBOTLASER1
# with laser_pose = that corrected pose and robot_pose = the line's odometry pose times
# M^-1, M = (MX, MY, MTHETA) (default 0 0 0): the laser then sits at M on the robot, and
# the robot_pose^-1 * laser_pose that a reader takes for the mount wanders by metres.
# Score it with (for a mount M, add --sensor-mount MX MY MTHETA: the relations are the
# laser's)
#   mrslam slam --log OUT.clf --config deploy/config/fastslam.pbtxt --trajectory T
#   mrslam eval --trajectory T --relations ../shared/datasets/intel.relations
import math
import sys

src, corrected_path, out = sys.argv[1], sys.argv[2], sys.argv[3]
mount = tuple(float(v) for v in sys.argv[4:7]) if len(sys.argv) >= 7 else (0.0, 0.0, 0.0)


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


def text(p):
    return ['%.6f' % p[0], '%.6f' % p[1], '%.6f' % math.atan2(math.sin(p[2]), math.cos(p[2]))]


laser_from_robot = inverse(mount)
corrected = {}
for line in open(corrected_path):
    f = line.split()
    corrected[round(float(f[0]), 6)] = (float(f[1]), float(f[2]), float(f[3]))
written = 0
with open(out, 'w') as log:
    for line in open(src):
        fields = line.split()
        if line.startswith('#'):
            log.write(line)
            continue
        if not fields or fields[0] != 'FLASER':
            continue
        n = int(fields[1])
        ranges = fields[2:2 + n]
        _, _, _, ox, oy, ot, ipc, host, logger = fields[2 + n:]
        key = round(float(ipc), 6)
        if key not in corrected:
            continue
        robot = compose((float(ox), float(oy), float(ot)), laser_from_robot)
        log.write(' '.join(['ROBOTLASER1', '0', '%.9f' % (-math.pi / 2), '%.9f' % math.pi,
                            '%.9f' % (math.pi / n), '81.9', '0.01', '0', str(n)] + ranges +
                           ['0'] + text(corrected[key]) + text(robot) +
                           ['0', '0', '0.5', '0.5', '0', ipc, host, logger]) + '\n')
        written += 1
print('%s: %d ROBOTLASER1 lines' % (out, written))
