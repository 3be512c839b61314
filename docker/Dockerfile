# Debian 12 image with every dependency installed and the project built.
#   docker build -f docker/Dockerfile -t multicontact .
#   docker run --rm --cap-add NET_ADMIN multicontact scripts/mc test
#   docker run --rm --cap-add NET_ADMIN -v "$PWD/out:/src/out" multicontact   # the demo's report in ./out
# .dockerignore keeps the host's build/, logs/, out/ and .mc/ out of the image.
# NET_ADMIN lets `scripts/mc setup` add the loopback multicast route LCM needs at run time;
# the receive-buffer sysctls (net.core.rmem_*) must be raised on the host.
FROM debian:12
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ca-certificates \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
# What `scripts/mc setup` reads first (the Debian package list, the viewer's npm lock), so that
# the layer with the packages survives source edits.
COPY scripts/mc scripts/mc
COPY scripts/deps scripts/deps
COPY services/viewer/web/package.json services/viewer/web/package-lock.json services/viewer/web/
RUN MC_SKIP_NET_SETUP=1 scripts/mc setup && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN MC_SKIP_NET_SETUP=1 scripts/mc build
CMD ["scripts/mc", "demo"]
