# rhizod in a container: Debian 12, the same install-deps.sh as every other build, a non-root
# user, the database on a volume. Build from the repository root:
#   docker build -f deploy/Dockerfile -t rhizod .
#   docker run -p 50051:50051 -v rhizo-data:/data rhizod
FROM debian:12
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -G Ninja -DRHIZO_BUILD_TESTS=OFF -DRHIZO_BUILD_BENCH=OFF \
    && cmake --build /build --target rhizod rhizo \
    && install -m 0755 /build/server/rhizod /build/client/rhizo /usr/local/bin/ \
    && rm -rf /build /src
RUN useradd --system --home-dir /data --shell /usr/sbin/nologin rhizo \
    && mkdir -p /data && chown rhizo:rhizo /data
USER rhizo
VOLUME /data
EXPOSE 50051
# Inside the container it listens on every interface; publish the port only where intended.
ENTRYPOINT ["rhizod", "--listen", "0.0.0.0:50051", "--db", "/data/rhizo.db"]
