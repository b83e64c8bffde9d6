# The whole system as containers: a Fast DDS discovery server and the six services, one container
# each, from one image (docker/Dockerfile). Works with docker-compose v1 (1.27+) and
# `docker compose` v2.
#
#   bash docker/base-image.sh                      # only where no image registry is reachable
#   docker build -f docker/Dockerfile -t ftwire:latest .
#   docker-compose -f deploy/docker-compose.yml up -d
#   ftwire status --domain 42 --discovery-server 127.0.0.1:11811    # six services, state ok
#   docker-compose -f deploy/docker-compose.yml down               # `down -v` also forgets
#                                                                  # the identified wire
#
# Host networking (no bridge network): DDS discovery and data stay on this machine's interfaces,
# and the operator's `ftwire` on the host (or a planner on a workstation) reaches the services
# directly. Every participant is a client of the discovery server (no multicast needed); the
# host CLI joins with --discovery-server (or ROS_DISCOVERY_SERVER) and the same profile.
#
# Settings (environment of `docker-compose`, or an .env file next to this one):
#   FTWIRE_DOMAIN             DDS domain id (default 42)
#   FTWIRE_DDS_PROFILE        udp-only (default: UDPv4 on every interface, no shared memory:
#                             containers do not share /dev/shm) or localhost (UDPv4 on 127.0.0.1
#                             only, discovery server included: nothing leaves this host)
#   FTWIRE_DISCOVERY_ADDRESS  where the discovery server listens (default 0.0.0.0; 127.0.0.1 with
#                             the localhost profile)
#   FTWIRE_DISCOVERY_PORT     its UDP port (default 11811)
#   FTWIRE_DISCOVERY_SERVER   what the services connect to (default 127.0.0.1:11811; set it to
#                             the same port as FTWIRE_DISCOVERY_PORT; empty: no discovery server,
#                             multicast discovery)
#   FTWIRE_IMAGE              image (default ftwire:latest)
#
# Health: a service is healthy while it publishes health "ok" on the domain (docker/healthcheck.sh,
# which runs `ftwire status --json` in the container); the discovery server while it listens.
# Restart policy unless-stopped: a crashed service comes back, `docker-compose stop/kill` stays.
# Shutdown: SIGTERM, which every service handles (exit 0 within its grace period); SIGINT for
# the discovery server.

x-ftwire: &ftwire
  image: ${FTWIRE_IMAGE:-ftwire:latest}
  build: {context: .., dockerfile: docker/Dockerfile}
  network_mode: host
  restart: unless-stopped
  stop_signal: SIGTERM
  stop_grace_period: 10s
  environment:
    FTWIRE_DOMAIN: "${FTWIRE_DOMAIN:-42}"
    FTWIRE_DISCOVERY_SERVER: "${FTWIRE_DISCOVERY_SERVER-127.0.0.1:11811}"
    FASTRTPS_DEFAULT_PROFILES_FILE: "/etc/ftwire/dds/profiles-${FTWIRE_DDS_PROFILE:-udp-only}.xml"
  depends_on:
    discovery: {condition: service_healthy}

x-health: &health
  interval: 10s
  timeout: 10s
  retries: 3
  start_period: 30s

services:
  discovery:
    <<: *ftwire
    command: ["fast-discovery-server", "-i", "0",
              "-l", "${FTWIRE_DISCOVERY_ADDRESS:-0.0.0.0}", "-p", "${FTWIRE_DISCOVERY_PORT:-11811}",
              "-x", "/etc/ftwire/dds/discovery-server-${FTWIRE_DDS_PROFILE:-udp-only}.xml"]
    depends_on: []
    stop_signal: SIGINT  # fast-discovery-server ends on SIGINT; as pid 1 it ignores SIGTERM
    healthcheck:
      <<: *health
      test: ["CMD", "ftwire-healthcheck", "--discovery-server", "${FTWIRE_DISCOVERY_PORT:-11811}"]
      interval: 2s
      start_period: 5s
  sim:
    <<: *ftwire
    command: ["ftwire-sim", "--config", "/etc/ftwire/config/ftwire.yaml",
              "--domain", "${FTWIRE_DOMAIN:-42}", "--discovery-server", "${FTWIRE_DISCOVERY_SERVER-127.0.0.1:11811}"]
    healthcheck: {<<: *health, test: ["CMD", "ftwire-healthcheck", "ftwire-sim"]}
  sensing:
    <<: *ftwire
    command: ["ftwire-sensing", "--config", "/etc/ftwire/config/ftwire.yaml",
              "--domain", "${FTWIRE_DOMAIN:-42}", "--discovery-server", "${FTWIRE_DISCOVERY_SERVER-127.0.0.1:11811}"]
    healthcheck: {<<: *health, test: ["CMD", "ftwire-healthcheck", "ftwire-sensing"]}
  shape:
    <<: *ftwire
    command: ["ftwire-shape", "--config", "/etc/ftwire/config/ftwire.yaml",
              "--domain", "${FTWIRE_DOMAIN:-42}", "--discovery-server", "${FTWIRE_DISCOVERY_SERVER-127.0.0.1:11811}"]
    healthcheck: {<<: *health, test: ["CMD", "ftwire-healthcheck", "ftwire-shape"]}
  identify:
    <<: *ftwire
    command: ["ftwire-identify", "--config", "/etc/ftwire/config/ftwire.yaml",
              "--domain", "${FTWIRE_DOMAIN:-42}", "--discovery-server", "${FTWIRE_DISCOVERY_SERVER-127.0.0.1:11811}"]
    volumes: ["ftwire-state:/var/lib/ftwire"]
    healthcheck: {<<: *health, test: ["CMD", "ftwire-healthcheck", "ftwire-identify"]}
  plan:
    <<: *ftwire
    command: ["ftwire-plan", "--config", "/etc/ftwire/config/ftwire.yaml",
              "--domain", "${FTWIRE_DOMAIN:-42}", "--discovery-server", "${FTWIRE_DISCOVERY_SERVER-127.0.0.1:11811}"]
    healthcheck: {<<: *health, test: ["CMD", "ftwire-healthcheck", "ftwire-plan"]}
  arm:
    <<: *ftwire
    command: ["ftwire-arm", "--config", "/etc/ftwire/config/ftwire.yaml",
              "--domain", "${FTWIRE_DOMAIN:-42}", "--discovery-server", "${FTWIRE_DISCOVERY_SERVER-127.0.0.1:11811}"]
    healthcheck: {<<: *health, test: ["CMD", "ftwire-healthcheck", "ftwire-arm"]}

volumes:
  ftwire-state: {}
