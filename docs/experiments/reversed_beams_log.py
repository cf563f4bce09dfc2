# A log whose laser counts its beams clockwise, for docs/results/services.md ("Beams
# counted clockwise"):
#   python3 docs/experiments/reversed_beams_log.py ../shared/datasets/intel.clf OUT.clf
# writes OUT.clf: every FLASER line as ROBOTLASER1 with its readings in reverse order,
# start angle +90 deg and resolution -1 deg (the same beams at the same bearings), the
# line's odometry pose as both laser_pose and robot_pose. Score it with
#   mrslam slam --log OUT.clf --config deploy/config/fastslam.pbtxt --trajectory T
#   mrslam eval --trajectory T --relations ../shared/datasets/intel.relations
import math
import sys

src, out = sys.argv[1], sys.argv[2]
written = 0
with open(src) as log, open(out, 'w') as reversed_log:
    for line in log:
        fields = line.split()
        if line.startswith('#'):
            reversed_log.write(line)
            continue
        if not fields or fields[0] != 'FLASER':
            continue
        n = int(fields[1])
        ranges = fields[2:2 + n][::-1]
        _, _, _, ox, oy, ot, ipc, host, logger = fields[2 + n:]
        pose = [ox, oy, ot]
        reversed_log.write(' '.join(['ROBOTLASER1', '0', '%.9f' % (math.pi / 2), '%.9f' % math.pi,
                                     '%.9f' % (-math.pi / n), '81.9', '0.01', '0', str(n)] +
                                    ranges + ['0'] + pose + pose +
                                    ['0', '0', '0.5', '0.5', '0', ipc, host, logger]) + '\n')
        written += 1
print('%s: %d ROBOTLASER1 lines' % (out, written))
