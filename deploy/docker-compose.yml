# The whole system as containers: one service per process, all on DDS domain 42 over UDP.
# Planning may run on another host: start only `plan` there with the same domain (and a
# discovery server if the network has no multicast: set ROS_DISCOVERY_SERVER / --discovery-server).
x-ftwire: &ftwire
  image: ftwire:latest
  build: {context: .., dockerfile: docker/Dockerfile}
  network_mode: host
  restart: unless-stopped
  environment:
    FASTRTPS_DEFAULT_PROFILES_FILE: /etc/ftwire/dds/profiles-udp-only.xml
  stop_signal: SIGTERM
  stop_grace_period: 10s

services:
  sim:
    <<: *ftwire
    command: ["ftwire-sim", "--config", "/etc/ftwire/config/ftwire.yaml"]
  sensing:
    <<: *ftwire
    command: ["ftwire-sensing", "--config", "/etc/ftwire/config/ftwire.yaml"]
    depends_on: [sim]
  shape:
    <<: *ftwire
    command: ["ftwire-shape", "--config", "/etc/ftwire/config/ftwire.yaml"]
    depends_on: [sensing]
  identify:
    <<: *ftwire
    command: ["ftwire-identify", "--config", "/etc/ftwire/config/ftwire.yaml"]
    volumes: ["ftwire-state:/var/lib/ftwire"]
    depends_on: [sensing]
  plan:
    <<: *ftwire
    command: ["ftwire-plan", "--config", "/etc/ftwire/config/ftwire.yaml"]
  arm:
    <<: *ftwire
    command: ["ftwire-arm", "--config", "/etc/ftwire/config/ftwire.yaml"]
    depends_on: [sensing, shape]

volumes:
  ftwire-state: {}
