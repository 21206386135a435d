# The rzero image: `selfplay` (the learner and actors of a scaled-out run), `arena` and `play`.
# Build from the repository root: docker build -f deploy/Dockerfile -t rzero:0.1.0 .
# (podman: the same with `podman build`; without Docker Hub, deploy/image.sh builds the same
# image from Debian's packages and a host build, with deploy/Dockerfile.prebuilt.)

FROM rust:1.95-slim-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked -p rzero-selfplay -p rzero-arena --bins

FROM debian:bookworm-slim
# tini is PID 1: it passes SIGTERM on to selfplay (a process that is PID 1 itself ignores it).
RUN apt-get update \
 && apt-get install -y --no-install-recommends ca-certificates tini \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --uid 10001 --user-group --home-dir /srv/rzero --create-home rzero
COPY --from=build /src/target/release/selfplay /src/target/release/arena /src/target/release/play /usr/local/bin/
USER 10001:10001
WORKDIR /srv/rzero
ENTRYPOINT ["tini", "--", "selfplay"]
CMD ["--help"]
