# docker compose -f deploy/compose.yaml up -d                          plain TCP, router on 7447
# docker compose -f deploy/compose.yaml --profile tls up -d router-tls replica-tls-1 replica-tls-2
#                                                                       TLS + mutual TLS + access control, router on 7448
# Scale the plain replicas: docker compose -f deploy/compose.yaml up -d --scale replica=4
name: stairs

x-replica: &replica
  build:
    context: ..
    dockerfile: deploy/Dockerfile
  image: stairs:latest
  restart: unless-stopped
  stop_grace_period: 60s

services:
  router:
    image: eclipse/zenoh:1.10.2
    command: ["-c", "/etc/zenoh/router.json5"]
    volumes:
      - ./zenoh/router.json5:/etc/zenoh/router.json5:ro
    ports:
      - "7447:7447"
      - "8000:8000"
    restart: unless-stopped

  # Each replica names itself <host>-<pid>, unique per container, so it scales with --scale.
  replica:
    <<: *replica
    command: ["stairs", "serve", "--connect", "tcp/router:7447", "--mode", "client"]
    deploy:
      replicas: 2
    depends_on: [router]

  router-tls:
    image: eclipse/zenoh:1.10.2
    profiles: ["tls"]
    command: ["-c", "/etc/zenoh/router-tls.json5"]
    volumes:
      - ./zenoh/router-tls.json5:/etc/zenoh/router-tls.json5:ro
      - ./certs:/certs:ro
    ports:
      - "7448:7448"
    restart: unless-stopped

  replica-tls-1:
    <<: *replica
    profiles: ["tls"]
    environment:
      ZENOH_CONFIG: /etc/stairs/service-tls.json5
    volumes:
      - ./zenoh/service-tls.json5:/etc/stairs/service-tls.json5:ro
      - ./certs:/certs:ro
    command: ["stairs", "serve", "--replica", "replica-tls-1"]
    depends_on: [router-tls]

  replica-tls-2:
    <<: *replica
    profiles: ["tls"]
    environment:
      ZENOH_CONFIG: /etc/stairs/service-tls.json5
    volumes:
      - ./zenoh/service-tls.json5:/etc/stairs/service-tls.json5:ro
      - ./certs:/certs:ro
    command: ["stairs", "serve", "--replica", "replica-tls-2"]
    depends_on: [router-tls]
