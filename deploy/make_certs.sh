#!/usr/bin/env bash
# A private CA and one certificate per host, for TLS and mutual TLS between mpdqn processes.
#   deploy/make_certs.sh DIR HOST [HOST ...]
# writes DIR/ca.pem, DIR/ca.key (keep it offline), and for each HOST DIR/HOST.pem, DIR/HOST.key:
# an EC P-256 key and a certificate signed by the CA with HOST in its SAN (as IP when it is an
# address, else as DNS name), valid 825 days, usable both as a server and as a client
# certificate (serverAuth, clientAuth). HOST may list several names, comma-separated: one
# certificate for all of them, named after the first. Existing files are kept (the CA is made
# once).
# Example: deploy/make_certs.sh certs 127.0.0.1 learner.example.org,10.0.0.5
set -euo pipefail
(($# >= 2)) || { echo "usage: $0 DIR HOST [HOST ...]" >&2; exit 2; }
command -v openssl >/dev/null || { echo "make_certs: needs openssl (apt-get install openssl)" >&2; exit 2; }
dir=$1; shift
mkdir -p "$dir"
umask 077
if [[ ! -s $dir/ca.pem ]]; then
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 825 \
    -subj "/CN=mpdqn test CA" -keyout "$dir/ca.key" -out "$dir/ca.pem" 2>/dev/null
fi
for host in "$@"; do
  name=${host%%,*}
  [[ -s $dir/$name.pem ]] && continue
  san=""
  IFS=, read -ra names <<<"$host"
  for n in "${names[@]}"; do
    if [[ $n =~ ^[0-9.]+$ || $n == *:* ]]; then san+="${san:+,}IP:$n"; else san+="${san:+,}DNS:$n"; fi
  done
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj "/CN=$name" \
    -keyout "$dir/$name.key" -out "$dir/$name.csr" 2>/dev/null
  openssl x509 -req -in "$dir/$name.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" \
    -CAcreateserial -days 825 -out "$dir/$name.pem" \
    -extfile <(printf 'subjectAltName=%s\nextendedKeyUsage=serverAuth,clientAuth\nbasicConstraints=CA:FALSE\n' "$san") 2>/dev/null
  rm -f "$dir/$name.csr"
done
chmod 644 "$dir"/*.pem
echo "[certs] CA $dir/ca.pem; certificates: $*"
