# A log whose ODOM lines were stamped by another host's clock, for docs/results/services.md
# ("Odometry stamped by another clock"):
#   python3 docs/experiments/odometry_clock_log.py ../shared/datasets/fr079.clf OUT.clf 1.0
# writes OUT.clf: the log with every ODOM line's ipc_timestamp and logger_timestamp moved
# by +1.0 s (that clock ahead of the laser's; negative: behind), the lines kept in the
# order they were written, as they would arrive. Score it with
#   mrslam slam --log OUT.clf --config deploy/config/fastslam.pbtxt --trajectory T
#   mrslam eval --trajectory T --relations ../shared/datasets/fr079.relations --sensor-mount 0.04 0 0
import sys

src, out, shift_s = sys.argv[1], sys.argv[2], float(sys.argv[3])
moved = 0
with open(src) as log, open(out, 'w') as written:
    for line in log:
        if line.startswith('ODOM '):
            fields = line.split()
            fields[-3] = '%.6f' % (float(fields[-3]) + shift_s)  # ipc_timestamp
            fields[-1] = '%.6f' % (float(fields[-1]) + shift_s)  # logger_timestamp
            line = ' '.join(fields) + '\n'
            moved += 1
        written.write(line)
print('%s: %d ODOM lines moved by %+.3f s' % (out, moved, shift_s))
