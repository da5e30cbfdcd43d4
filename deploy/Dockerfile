# The stairs planning service: one replica per container, joining a zenoh router.
# Build: docker build -f deploy/Dockerfile -t stairs .   (or deploy/build-image.sh without a Docker engine)
ARG BASE_IMAGE=python:3.11-slim
FROM ${BASE_IMAGE}
# Optional: a CA bundle for pip and uv where the build network intercepts TLS (deploy/build-image.sh sets it).
ARG PIP_CERT

# tini forwards SIGTERM to `stairs serve`, which then finishes in-flight requests and exits 0;
# libgomp1 is the OpenMP runtime that the Pinocchio and CasADi wheels load.
# hadolint ignore=DL3008
RUN apt-get update \
    && apt-get install -y --no-install-recommends tini python3-venv libgomp1 \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/stairs/src
COPY pyproject.toml uv.lock README.md ./
COPY deploy/uv.txt ./deploy/uv.txt
COPY stairs ./stairs
COPY deploy/zenoh/service.json5 /etc/stairs/zenoh.json5

# The image holds exactly uv.lock, as `make install` does, less the development tools: uv comes
# hash-pinned from deploy/uv.txt into a venv of its own (removed after), --locked refuses a lock
# that does not match pyproject.toml; bytecode compiled once here, not by every start. A virtual
# environment works on both the official Python image and a plain Debian base.
RUN python3 -m venv /opt/uv \
    && /opt/uv/bin/pip install --no-cache-dir --require-hashes --no-deps -r deploy/uv.txt \
    && python3 -m venv /opt/stairs/venv \
    && env ${PIP_CERT:+SSL_CERT_FILE=$PIP_CERT} UV_PROJECT_ENVIRONMENT=/opt/stairs/venv \
       /opt/uv/bin/uv sync --locked --no-dev --no-editable --no-cache --compile-bytecode --quiet \
    && rm -rf /opt/uv \
    && groupadd --system --gid 10001 stairs && useradd --system --uid 10001 --gid 10001 --home-dir /nonexistent --shell /usr/sbin/nologin stairs \
    && mkdir -p /var/cache/stairs && chown 10001:10001 /var/cache/stairs

ENV PATH=/opt/stairs/venv/bin:$PATH \
    ZENOH_CONFIG=/etc/stairs/zenoh.json5 \
    CI=1 \
    PYTHONUNBUFFERED=1 \
    STAIRS_CACHE_DIR=/var/cache/stairs
USER 10001:10001
WORKDIR /tmp
# Train the default IK network of the paper's robot (neural-amortised) and the leg seed networks
# of the real robots that plan the default stairs now, so no first request pays for them; the
# short plans double as a smoke test of the installed planner.
RUN stairs warm --robot talos_legs --robot human && stairs plan --steps 1 --rate 100 --quiet
EXPOSE 7447
HEALTHCHECK --interval=30s --timeout=10s --start-period=60s --retries=3 CMD ["stairs", "health"]
ENTRYPOINT ["/usr/bin/tini", "--"]
CMD ["stairs", "serve"]
