#!/usr/bin/env bash
# Make a test CA and certificates for the TLS profile: router, service and client, each with a
# common name that the router's access control matches. Not for production: keep real keys in a
# secret store and rotate them as docs/deploy.md says.
# Usage: deploy/make-certs.sh [OUT_DIR (default deploy/certs)] [ROUTER_HOST (default router-tls)]
set -euo pipefail
out=${1:-"$(dirname "$0")/certs"}
router_host=${2:-router-tls}
days=${DAYS:-365}
mkdir -p "$out"
cd "$out"

key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }

key ca-key.pem
openssl req -x509 -new -key ca-key.pem -sha256 -days "$days" -subj "/CN=stairs-test-ca" -out ca.pem

issue() {  # name common-name [subjectAltName]
  key "$1-key.pem"
  openssl req -new -key "$1-key.pem" -subj "/CN=$2" -out "$1.csr"
  local ext
  ext=$(mktemp)
  printf 'basicConstraints=CA:FALSE\nkeyUsage=digitalSignature\nextendedKeyUsage=serverAuth,clientAuth\n' > "$ext"
  if [ -n "${3:-}" ]; then printf 'subjectAltName=%s\n' "$3" >> "$ext"; fi
  openssl x509 -req -in "$1.csr" -CA ca.pem -CAkey ca-key.pem -CAcreateserial -days "$days" -sha256 \
    -extfile "$ext" -out "$1.pem" 2>/dev/null
  rm -f "$1.csr" "$ext"
}

issue router stairs-router "DNS:$router_host,DNS:localhost,IP:127.0.0.1"
issue service stairs-service "DNS:stairs-service"
issue client stairs-client "DNS:stairs-client"
chmod 600 ./*-key.pem
echo "certificates in $out: ca.pem, router.pem, service.pem, client.pem (+ keys)"
