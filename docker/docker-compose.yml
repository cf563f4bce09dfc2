# The two-host split of deploy/rig/rig.sh in containers: the same commands, the same
# configs (deploy/config/*.pbtxt) and the same Cyclone XML (deploy/cyclonedds/<host>.xml),
# on a network with the rig's subnet, and a volume for the maps and recordings.
#   deploy/security/make-keystore.sh docker/keystore   # DDS Security: identities, once
#   docker compose -f docker/docker-compose.yml up
# Every service authenticates with its identity from docker/keystore (mounted read-only)
# and every topic is encrypted, as in deploy/up.sh and the rig.
# (Not run here: these machines have no Docker engine. tests/system/compose_test.sh checks
# that this file stays consistent with the rig.)
x-mrslam: &mrslam
  image: mrslam
  build:
    context: ..
    dockerfile: docker/Dockerfile
  volumes:
    - mrslam-data:/data
    - ./keystore:/keystore:ro
  # A crashed service comes back on its own (the rig's kill test does this by hand): the map
  # server reloads /data/map.lmap, the estimator resumes from its checkpoint.
  restart: on-failure

services:
  basestation-map-server:
    <<: *mrslam
    networks: {rig: {ipv4_address: 10.250.0.3}}
    command: >-
      mrslam-map-server --config deploy/config/map_server.pbtxt --domain 7
      --set dds.security.enclave=/keystore/enclaves/basestation/map_server
      --set dds.cyclone_config="file://deploy/cyclonedds/basestation.xml"
      --map /data/map.lmap --svg /data/map.svg
  basestation-recorder:
    <<: *mrslam
    network_mode: "service:basestation-map-server"
    command: >-
      mrslam-recorder --config deploy/config/recorder.pbtxt --domain 7
      --set dds.security.enclave=/keystore/enclaves/basestation/recorder
      --set dds.cyclone_config="file://deploy/cyclonedds/basestation.xml"
      --out /data/run.rec
  wheelchair-line-extractor:
    <<: *mrslam
    networks: {rig: {ipv4_address: 10.250.0.2}}
    command: >-
      mrslam-line-extractor --config deploy/config/line_extractor.pbtxt --domain 7
      --set dds.security.enclave=/keystore/enclaves/wheelchair/line_extractor
      --set dds.cyclone_config="file://deploy/cyclonedds/wheelchair.xml"
  wheelchair-estimator:
    <<: *mrslam
    network_mode: "service:wheelchair-line-extractor"
    command: >-
      mrslam-estimator --config deploy/config/estimator.pbtxt --domain 7
      --set dds.security.enclave=/keystore/enclaves/wheelchair/estimator
      --set dds.cyclone_config="file://deploy/cyclonedds/wheelchair.xml"
      --trajectory /data/trajectory.txt --checkpoint /data/estimator.checkpoint
  wheelchair-acquisition:
    <<: *mrslam
    network_mode: "service:wheelchair-line-extractor"
    depends_on: [wheelchair-line-extractor, wheelchair-estimator, basestation-map-server]
    # A replay restarted from its start would send the estimator back in data time; the rig
    # restarts it with --start-offset instead. A real sensor driver would restart here.
    restart: "no"
    command: >-
      mrslam-acquisition --domain 7
      --set dds.cyclone_config="file://deploy/cyclonedds/wheelchair.xml"
      --config deploy/config/acquisition.pbtxt
      --set dds.security.enclave=/keystore/enclaves/wheelchair/acquisition sim --rate 10

networks:
  rig:
    driver: bridge
    ipam:
      config:
        - subnet: 10.250.0.0/29

volumes:
  mrslam-data:
