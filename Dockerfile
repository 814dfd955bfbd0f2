# psplab in a container: the dashboard on http://localhost:8080.
#   docker build -t psplab . && docker run --rm -p 8080:8080 -v psplab-data:/data psplab
# The store (sessions, rules, the class) lives in the /data volume: a restart restores it.
# Writes need a token (generated at start unless --token): the server prints http://0.0.0.0:8080/?token=…
# on start — open http://localhost:8080/?token=… to use the control panel. Behind a TLS proxy add
# --public-url https://NAME/ --trusted-proxy CIDR (deploy/README.md).
# Every RUN step is a script that CI runs too (scripts/test.sh; tests/docker/runtime_stage.test.js
# stages the runtime files and runs them as a non-root user).

# --- build: the README's build script (packages, CMake release preset, npm ci for web/), the binary only ---
FROM debian:bookworm AS build
WORKDIR /src
COPY . .
RUN bash scripts/build.sh --app-only && bash scripts/stage-runtime.sh /stage

# --- runtime: the binary, web/ with its npm files, assets/ — nothing else ---
FROM debian:bookworm
COPY scripts/install-runtime.sh /usr/local/lib/psplab/install-runtime.sh
RUN bash /usr/local/lib/psplab/install-runtime.sh --user psplab --data /data && rm -rf /var/lib/apt/lists/*
COPY --from=build /stage /opt/psplab
VOLUME /data
USER psplab
WORKDIR /opt/psplab
EXPOSE 8080
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s CMD curl -fsS http://127.0.0.1:8080/api/v1/healthz || exit 1
ENTRYPOINT ["/opt/psplab/bin/psplab"]
# Inside a container the server cannot know the names it is reached by (the host's name, its LAN
# address, a port mapping), so it answers to any Host; writes still need the printed token.
CMD ["serve", "--host", "0.0.0.0", "--port", "8080", "--web", "/opt/psplab/web", "--demos", "/opt/psplab/assets/scenarios", "--allow-host", "*", "--data", "/data"]
