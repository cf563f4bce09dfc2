# Logs with odometry faults, made from intel.clf, for the odometry resets and pauses
# (docs/results/services.md, "Odometry resets and pauses"):
#   python3 docs/experiments/odometry_faults_logs.py ../shared/datasets/intel.clf OUTDIR
# writes OUTDIR/intel_robotlaser.clf (every FLASER line as ROBOTLASER1, its odometry pose
# embedded, no ODOM lines), OUTDIR/intel_reset.clf (the same, the odometry's frame moved
# by 10 m, -5 m and turned by 1 rad from the 5001st scan on: a driver restart) and
# OUTDIR/intel_pause.clf (intel.clf with every line from 1000 to 1030 s after its first
# stamp cut out: a logging pause while the robot moves). Score each with
#   mrslam slam --log LOG --config deploy/config/fastslam.pbtxt --trajectory T
#   mrslam eval --trajectory T --relations ../shared/datasets/intel.relations
import math, os, sys

src, out_dir = sys.argv[1], sys.argv[2]
os.makedirs(out_dir, exist_ok=True)
lines = open(src).read().split('\n')
first_stamp = 976052857.0  # intel.clf's first ipc_timestamp


def robot_laser(fields, frame=None):
    """A FLASER line as ROBOTLASER1 (180 beams over 180 deg); frame maps odometry poses."""
    n = int(fields[1])
    ranges = fields[2:2 + n]
    _, _, _, ox, oy, ot, ipc, host, logger = fields[2 + n:]
    ox, oy, ot = float(ox), float(oy), float(ot)
    if frame:
        ox, oy, ot = frame(ox, oy, ot)
    pose = ['%.6f' % ox, '%.6f' % oy, '%.6f' % ot]
    return ' '.join(['ROBOTLASER1', '0', '%.9f' % (-math.pi / 2), '%.9f' % math.pi,
                     '%.9f' % (math.pi / n), '81.9', '0.01', '0', str(n)] + ranges + ['0'] +
                    pose + pose + ['0', '0', '0.5', '0.5', '0', ipc, host, logger])


def reset(x, y, th):
    c, s = math.cos(1.0), math.sin(1.0)
    return c * x - s * y + 10.0, s * x + c * y - 5.0, th + 1.0


with open(os.path.join(out_dir, 'intel_robotlaser.clf'), 'w') as plain, \
        open(os.path.join(out_dir, 'intel_reset.clf'), 'w') as reset_log:
    scans = 0
    for line in lines:
        fields = line.split()
        if line.startswith('#'):
            plain.write(line + '\n')
            reset_log.write(line + '\n')
        elif fields and fields[0] == 'FLASER':
            scans += 1
            plain.write(robot_laser(fields) + '\n')
            reset_log.write(robot_laser(fields, reset if scans > 5000 else None) + '\n')

with open(os.path.join(out_dir, 'intel_pause.clf'), 'w') as pause_log:
    for line in lines:
        fields = line.split()
        if fields and not line.startswith('#'):
            t = float(fields[-3]) - first_stamp
            if 1000.0 <= t < 1030.0:
                continue
        if line:
            pause_log.write(line + '\n')
