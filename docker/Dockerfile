# ftwire on Debian 12, two stages:
#   build    the project's own dependency script (group `build`: no LibTorch, no lint or test
#            tools), then a Release build of the six services and the CLI only (no tests, no
#            benchmarks, FTWIRE_WITH_TORCH=OFF: the image runs the analytic shape backends; the
#            learned ones say they are unavailable), installed to
#            /opt/ftwire;
#   runtime  BASE plus the Debian packages that own the shared libraries the installed binaries
#            load (found with ldd in the build stage, so the list cannot drift), a non-root user,
#            the binaries, Fast DDS profiles, scenes and deploy/config/* (docker/runtime-setup.sh).
#
#   bash docker/base-image.sh                 # debian:12 from Debian packages, when no registry
#   docker build -f docker/Dockerfile -t ftwire:latest .
#   docker-compose -f deploy/docker-compose.yml up -d      (or: docker compose …)
#
# docker/Dockerfile.prebuilt is the same runtime stage from binaries built outside the image
# (docker/stage-prebuilt.sh; what the ctest e2e_compose builds, tag ftwire:ci).
#
# Build arguments: BASE (default debian:12), JOBS (compile jobs, default 2).
ARG BASE=debian:12

FROM ${BASE} AS build
ARG JOBS=2
ENV DEBIAN_FRONTEND=noninteractive
COPY deploy/install-deps.sh /tmp/install-deps.sh
# man1: openjdk's postinst (fastddsgen is Java) fails without it on slim bases.
RUN mkdir -p /usr/share/man/man1 && bash /tmp/install-deps.sh build && rm -rf /var/lib/apt/lists/*
WORKDIR /src
# Only what the services and the CLI are built from: an edit under tests/, docker/ or
# deploy/config does not invalidate the compile layer.
COPY CMakeLists.txt CMakePresets.json ./
COPY cmake cmake
COPY idl idl
COPY common common
COPY services services
COPY deploy/dds deploy/dds
COPY deploy/scenes deploy/scenes
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFTWIRE_WITH_TORCH=OFF \
      -DFTWIRE_BUILD_TESTS=OFF -DFTWIRE_BUILD_BENCH=OFF \
    && cmake --build /build -j "${JOBS}" --target \
      ftwire ftwire-sim ftwire-sensing ftwire-shape ftwire-identify ftwire-plan ftwire-arm \
    && cmake --install /build --prefix /opt/ftwire --strip \
    && rm -rf /build
# The runtime packages: owners of every shared library the binaries (and the discovery server)
# load (docker/runtime-setup.sh, shared with docker/Dockerfile.prebuilt; copied after the
# compile so that an edit of it does not recompile).
COPY docker/runtime-setup.sh /tmp/runtime-setup.sh
RUN bash /tmp/runtime-setup.sh packages /opt/ftwire /opt/ftwire/share/ftwire/runtime-packages.txt \
      /usr/bin/fast-discovery-server

FROM ${BASE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
# docker/runtime-setup.sh: the runtime packages, the non-root user ftwire (uid 10001) and
# /var/lib/ftwire (identify's state: a named volume in compose), then the /etc/ftwire links and
# a check that every shared library resolves; docker/Dockerfile.prebuilt runs the same script.
COPY docker/runtime-setup.sh /usr/local/lib/ftwire/runtime-setup.sh
COPY --from=build /opt/ftwire/share/ftwire/runtime-packages.txt /tmp/runtime-packages.txt
RUN bash /usr/local/lib/ftwire/runtime-setup.sh system /tmp/runtime-packages.txt \
    && rm -f /tmp/runtime-packages.txt
COPY --from=build /usr/bin/fast-discovery-server /usr/local/bin/fast-discovery-server
COPY --from=build /opt/ftwire /opt/ftwire
COPY docker/healthcheck.sh /opt/ftwire/bin/ftwire-healthcheck
COPY deploy/config /etc/ftwire/config
RUN bash /usr/local/lib/ftwire/runtime-setup.sh finish
# Keep in step with the end of docker/Dockerfile.prebuilt.
ENV PATH=/opt/ftwire/bin:$PATH \
    FASTRTPS_DEFAULT_PROFILES_FILE=/etc/ftwire/dds/profiles-udp-only.xml
USER ftwire
WORKDIR /var/lib/ftwire
STOPSIGNAL SIGTERM
CMD ["ftwire", "--help"]
