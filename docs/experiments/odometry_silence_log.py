# A log whose odometry falls silent while the laser goes on (a dead encoder driver), for
# docs/results/services.md ("Odometry resets and pauses"):
#   python3 docs/experiments/odometry_silence_log.py ../shared/datasets/fr079.clf OUT.clf 300 330
# writes OUT.clf: the log with its ODOM lines from 300 to 330 s after its first stamp cut
# out, every other line kept. Score it with
#   mrslam slam --log OUT.clf --config deploy/config/fastslam.pbtxt --trajectory T
#   mrslam eval --trajectory T --relations ../shared/datasets/fr079.relations --sensor-mount 0.04 0 0
import sys

src, out, start_s, end_s = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
first = None
cut = 0
with open(src) as log, open(out, 'w') as kept:
    for line in log:
        fields = line.split()
        if fields and not line.startswith('#'):
            stamp = float(fields[-3])  # ipc_timestamp
            first = stamp if first is None else first
            if fields[0] == 'ODOM' and start_s <= stamp - first < end_s:
                cut += 1
                continue
        kept.write(line)
print('%s: %d ODOM lines cut' % (out, cut))
