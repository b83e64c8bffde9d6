# ftwire on Debian 12: dependencies from the project's own script, then a Release build.
#   docker build -f docker/Dockerfile -t ftwire .
#   docker compose -f deploy/docker-compose.yml up
FROM debian:12 AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
COPY deploy/install-deps.sh deploy/install-deps.sh
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates \
    && bash deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake --preset release -DFTWIRE_BUILD_TESTS=OFF -DFTWIRE_BUILD_BENCH=OFF \
    && cmake --build --preset release \
    && cmake --install build/release --prefix /opt/ftwire

FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/ftwire /opt/ftwire
COPY deploy/dds /etc/ftwire/dds
COPY deploy/config /etc/ftwire/config
COPY deploy/scenes /etc/ftwire/scenes
ENV PATH=/opt/ftwire/bin:$PATH \
    FASTRTPS_DEFAULT_PROFILES_FILE=/etc/ftwire/dds/profiles-udp-only.xml
CMD ["ftwire", "--help"]
