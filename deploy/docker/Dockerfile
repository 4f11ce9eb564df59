# mpdqn image: every binary (env server, learner, actor, mpdqnctl, mpdqn-train) on Debian 12 with
# the same Debian packages as tools/setup.sh, run as a non-root user.
#   docker build -f deploy/docker/Dockerfile -t mpdqn:latest .
# Stage 1 builds with tools/setup.sh; stage 2 carries the binaries, the presets and only the
# runtime libraries.
FROM debian:12 AS build
WORKDIR /src
COPY . .
RUN rm -rf build && MPDQN_BUILD_TYPE=Release bash tools/setup.sh

FROM debian:12
RUN apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libtorch1.13 libgrpc++1.51 libprotobuf32 libspdlog1.10 libabsl20220623 libopenblas0-pthread \
      ca-certificates && rm -rf /var/lib/apt/lists/* && \
    useradd --system --uid 10001 --home-dir /var/lib/mpdqn --create-home mpdqn
COPY --from=build /src/build/env_server/mpdqn-env-server /src/build/learner/service/mpdqn-learner \
     /src/build/actor/mpdqn-actor /src/build/tools/ctl/mpdqnctl /src/build/tools/train/mpdqn-train \
     /usr/local/bin/
COPY --from=build /src/deploy/configs /opt/mpdqn/configs
USER 10001
WORKDIR /var/lib/mpdqn
