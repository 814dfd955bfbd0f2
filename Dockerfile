# psplab in a container: `docker build -t psplab . && docker run --rm -p 8080:8080 psplab`.
# The build runs the same script as the README's commands (scripts/build.sh), so CI exercises it.
FROM debian:bookworm
WORKDIR /opt/psplab
COPY . .
RUN bash scripts/build.sh && rm -rf /var/lib/apt/lists/*
EXPOSE 8080
ENTRYPOINT ["/opt/psplab/build/release/server/psplab"]
CMD ["run", "assets/scenarios/circle-dgfnc.json", "--out", "/tmp/psplab-out"]
