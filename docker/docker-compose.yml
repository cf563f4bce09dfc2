# The two-robot rig of deploy/rig/rig.sh (`run --robots 2`) in containers: two wheelchairs
# and one base station, the same commands, the same configs (deploy/config/*.pbtxt) and the
# same Cyclone XML (deploy/cyclonedds/<host>.xml), on a bridge network with the rig's
# subnet and multicast discovery across it, and a volume per host for its outputs.
#   wheelchair1  10.250.0.2  acquisition (scenario loop), line extractor, estimator
#   wheelchair2  10.250.0.4  the same three, scenario lshape (another world: mixing shows)
#   basestation  10.250.0.3  a map server and a recorder per robot, the web view (:8480)
# The services of one host share its network namespace (network_mode: service:<the first
# of that host>), as the rig's processes share one namespace per host.
# Every service authenticates with its identity from docker/keystore (mounted read-only)
# and every topic is encrypted, as in deploy/up.sh and the rig.
#
# Run and checked by deploy/compose-test.sh (deploy/test.sh runs it where Docker can
# start): a private dockerd, the debian:bookworm base made with mmdebstrap, the image, the
# keystore, `up`, both replays to their end, then the rig test's checks for each robot.
# By hand, with a Docker engine that has the image debian:bookworm:
#   deploy/security/make-keystore.sh docker/keystore   # DDS Security: identities, once
#   docker build --network host -f docker/Dockerfile -t mrslam .
#   docker-compose -f docker/docker-compose.yml up
# The outputs: /data/wheelchairN/ (trajectory, checkpoint, truth) in the volume of
# wheelchairN, /data/wheelchairN/ (map, SVG, recording) in the base station's volume.
# tests/system/compose_test.sh (ctest) checks without Docker that this file stays
# consistent with the rig, the configs and the security policy.
x-mrslam: &mrslam
  image: mrslam
  build:
    context: ..
    dockerfile: docker/Dockerfile
    network: host
  # A crashed service comes back on its own (the rig's kill test does this by hand): the map
  # server reloads its map file, the estimator resumes from its checkpoint.
  restart: on-failure

x-wheelchair1: &wheelchair1
  <<: *mrslam
  volumes:
    - wheelchair1-data:/data/wheelchair1
    - ./keystore:/keystore:ro
x-wheelchair2: &wheelchair2
  <<: *mrslam
  volumes:
    - wheelchair2-data:/data/wheelchair2
    - ./keystore:/keystore:ro
x-basestation: &basestation
  <<: *mrslam
  volumes:
    - basestation-data:/data
    - ./keystore:/keystore:ro

services:
  # --- wheelchair1 (10.250.0.2) ---
  wheelchair1-line-extractor:
    <<: *wheelchair1
    networks: {rig: {ipv4_address: 10.250.0.2}}
    command: >-
      mrslam-line-extractor --config deploy/config/line_extractor.pbtxt --domain 7
      --set dds.robot_id=wheelchair1
      --set dds.security.enclave=/keystore/enclaves/wheelchair1/line_extractor
      --set dds.cyclone_config=file://deploy/cyclonedds/wheelchair.xml
  wheelchair1-estimator:
    <<: *wheelchair1
    network_mode: "service:wheelchair1-line-extractor"
    command: >-
      mrslam-estimator --config deploy/config/estimator.pbtxt --domain 7
      --set dds.robot_id=wheelchair1
      --set dds.security.enclave=/keystore/enclaves/wheelchair1/estimator
      --set dds.cyclone_config=file://deploy/cyclonedds/wheelchair.xml
      --trajectory /data/wheelchair1/trajectory.txt
      --checkpoint /data/wheelchair1/estimator.checkpoint
  wheelchair1-acquisition:
    <<: *wheelchair1
    network_mode: "service:wheelchair1-line-extractor"
    depends_on: [wheelchair1-line-extractor, wheelchair1-estimator,
                 basestation-map-server-wheelchair1, basestation-recorder-wheelchair1]
    # Started after its consumers (it waits for readers of its scans, but with two robots
    # on one domain the other robot's readers count too). A replay restarted from its start
    # would send the estimator back in data time; the rig restarts it with --start-offset
    # instead. A real sensor driver would restart here.
    restart: "no"
    command: >-
      mrslam-acquisition --config deploy/config/acquisition.pbtxt --domain 7
      --set dds.robot_id=wheelchair1
      --set dds.security.enclave=/keystore/enclaves/wheelchair1/acquisition
      --set dds.cyclone_config=file://deploy/cyclonedds/wheelchair.xml
      sim --rate 10 --set truth_out=/data/wheelchair1/truth.txt

  # --- wheelchair2 (10.250.0.4) ---
  wheelchair2-line-extractor:
    <<: *wheelchair2
    networks: {rig: {ipv4_address: 10.250.0.4}}
    command: >-
      mrslam-line-extractor --config deploy/config/line_extractor.pbtxt --domain 7
      --set dds.robot_id=wheelchair2
      --set dds.security.enclave=/keystore/enclaves/wheelchair2/line_extractor
      --set dds.cyclone_config=file://deploy/cyclonedds/wheelchair2.xml
  wheelchair2-estimator:
    <<: *wheelchair2
    network_mode: "service:wheelchair2-line-extractor"
    command: >-
      mrslam-estimator --config deploy/config/estimator.pbtxt --domain 7
      --set dds.robot_id=wheelchair2
      --set dds.security.enclave=/keystore/enclaves/wheelchair2/estimator
      --set dds.cyclone_config=file://deploy/cyclonedds/wheelchair2.xml
      --trajectory /data/wheelchair2/trajectory.txt
      --checkpoint /data/wheelchair2/estimator.checkpoint
  wheelchair2-acquisition:
    <<: *wheelchair2
    network_mode: "service:wheelchair2-line-extractor"
    depends_on: [wheelchair2-line-extractor, wheelchair2-estimator,
                 basestation-map-server-wheelchair2, basestation-recorder-wheelchair2]
    restart: "no"
    command: >-
      mrslam-acquisition --config deploy/config/acquisition.pbtxt --domain 7
      --set dds.robot_id=wheelchair2
      --set dds.security.enclave=/keystore/enclaves/wheelchair2/acquisition
      --set dds.cyclone_config=file://deploy/cyclonedds/wheelchair2.xml
      sim --rate 10 --set scenario=lshape --set truth_out=/data/wheelchair2/truth.txt

  # --- basestation (10.250.0.3): one map server and one recorder per robot, the web view ---
  basestation-map-server-wheelchair1:
    <<: *basestation
    networks: {rig: {ipv4_address: 10.250.0.3}}
    command: >-
      mrslam-map-server --config deploy/config/map_server.pbtxt --domain 7
      --set dds.robot_id=wheelchair1
      --set dds.security.enclave=/keystore/enclaves/basestation/map_server
      --set dds.cyclone_config=file://deploy/cyclonedds/basestation.xml
      --map /data/wheelchair1/map.lmap --svg /data/wheelchair1/map.svg
  basestation-map-server-wheelchair2:
    <<: *basestation
    network_mode: "service:basestation-map-server-wheelchair1"
    command: >-
      mrslam-map-server --config deploy/config/map_server.pbtxt --domain 7
      --set dds.robot_id=wheelchair2
      --set dds.security.enclave=/keystore/enclaves/basestation/map_server
      --set dds.cyclone_config=file://deploy/cyclonedds/basestation.xml
      --map /data/wheelchair2/map.lmap --svg /data/wheelchair2/map.svg
  basestation-recorder-wheelchair1:
    <<: *basestation
    network_mode: "service:basestation-map-server-wheelchair1"
    command: >-
      mrslam-recorder --config deploy/config/recorder.pbtxt --domain 7
      --set dds.robot_id=wheelchair1
      --set dds.security.enclave=/keystore/enclaves/basestation/recorder
      --set dds.cyclone_config=file://deploy/cyclonedds/basestation.xml
      --out /data/wheelchair1/run.rec
  basestation-recorder-wheelchair2:
    <<: *basestation
    network_mode: "service:basestation-map-server-wheelchair1"
    command: >-
      mrslam-recorder --config deploy/config/recorder.pbtxt --domain 7
      --set dds.robot_id=wheelchair2
      --set dds.security.enclave=/keystore/enclaves/basestation/recorder
      --set dds.cyclone_config=file://deploy/cyclonedds/basestation.xml
      --out /data/wheelchair2/run.rec
  basestation-web:
    <<: *basestation
    network_mode: "service:basestation-map-server-wheelchair1"
    command: >-
      mrslam-web --config deploy/config/web.pbtxt --listen 0.0.0.0:8480 --domain 7
      --set dds.security.enclave=/keystore/enclaves/basestation/web
      --set dds.cyclone_config=file://deploy/cyclonedds/basestation.xml

networks:
  rig:
    driver: bridge
    ipam:
      config:
        - subnet: 10.250.0.0/29
          gateway: 10.250.0.1

volumes:
  wheelchair1-data:
  wheelchair2-data:
  basestation-data:
