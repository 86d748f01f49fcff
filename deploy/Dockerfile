# bearingdx image: build stage from Debian 12 with the project's own install script, then a
# slim runtime stage with a non-root user and the default database.
#   docker build -f deploy/Dockerfile -t bearingdx .
FROM debian:12 AS build
WORKDIR /src
COPY deploy/install-deps.sh deploy/install-deps.sh
RUN bash deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBEARINGDX_BUILD_TESTS=OFF \
      -DBEARINGDX_BUILD_BENCH=OFF \
 && cmake --build build --target diagd diagctl bdxtool

FROM debian:12 AS runtime
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh --runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
 && useradd --system --uid 10001 --home-dir /var/lib/bearingdx --create-home bearingdx \
 && mkdir -p /var/lib/bearingdx/data && chown bearingdx /var/lib/bearingdx/data
COPY --from=build /src/build/server/diagd /src/build/client/diagctl /src/build/offline/bdxtool \
     /usr/local/bin/
COPY deploy/default.db /usr/local/share/bearingdx/default.db
COPY deploy/calibration /usr/local/share/bearingdx/calibration
USER bearingdx
WORKDIR /var/lib/bearingdx
ENV BEARINGDX_LISTEN=0.0.0.0:50051 \
    BEARINGDX_DB=/var/lib/bearingdx/data/bearingdx.db \
    BEARINGDX_DEFAULT_DB=/usr/local/share/bearingdx/default.db \
    BEARINGDX_METRICS_LISTEN=0.0.0.0:9464
VOLUME ["/var/lib/bearingdx/data"]
EXPOSE 50051 9464
HEALTHCHECK --interval=10s --timeout=3s --start-period=20s --retries=3 \
  CMD ["diagctl", "--server", "127.0.0.1:50051", "health"]
ENTRYPOINT ["diagd"]
