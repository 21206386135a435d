# The rzero image: `selfplay` (the learner and actors of a scaled-out run), `arena` and `play`.
# Build from the repository root: docker build -f deploy/Dockerfile -t rzero:0.1.0 .

FROM rust:1.95-slim-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked -p rzero-selfplay -p rzero-arena --bins

FROM debian:bookworm-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends ca-certificates \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --uid 10001 --home-dir /srv/rzero --create-home rzero
COPY --from=build /src/target/release/selfplay /src/target/release/arena /src/target/release/play /usr/local/bin/
USER 10001
WORKDIR /srv/rzero
ENTRYPOINT ["selfplay"]
CMD ["--help"]
