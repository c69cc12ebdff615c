# mmsim: the macro–micro cable robot simulator server.
# Build stage: the same install script the Makefile (and so every test run) uses.
FROM debian:bookworm-slim AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
COPY web/package.json web/package-lock.json web/
RUN bash scripts/install-deps.sh
COPY Makefile ./
COPY server server
COPY tests tests
COPY bench bench
COPY scenarios scenarios
COPY robots robots
COPY protocol protocol
COPY web web
RUN make build BUILD=build

# Runtime stage: the binary, the viewer, the protocol, the scenarios and the robot files they name
# (robots/ beside scenarios/, where the server looks for a plain robot name), runtime libraries only.
FROM debian:bookworm-slim
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
    && useradd --system --home /opt/mmsim --shell /usr/sbin/nologin mmsim
WORKDIR /opt/mmsim
COPY --from=build /src/build/mmsim /usr/local/bin/mmsim
COPY --from=build /src/web/index.html /src/web/style.css web/
COPY --from=build /src/web/js web/js
COPY --from=build /src/web/node_modules/uplot/dist web/node_modules/uplot/dist
COPY --from=build /src/protocol protocol
COPY --from=build /src/scenarios scenarios
COPY --from=build /src/robots robots
USER mmsim
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["mmsim", "health", "--url", "http://127.0.0.1:8080/healthz"]
ENTRYPOINT ["mmsim", "serve", "--bind", "0.0.0.0", "--port", "8080"]
CMD ["--scenario", "scenarios/paper.json"]
