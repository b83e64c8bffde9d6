#!/usr/bin/env bash
# Makes the DDS Security files of ftwire (Fast DDS builtin plugins: PKI-DH authentication,
# Access-Permissions, AES-GCM-GMAC) with openssl: a CA, one identity per service and for the
# operator CLI, the governance document and one permissions document per identity, both signed
# by the CA (S/MIME). Nothing here is secret until this script runs: never commit its output.
#
# usage: deploy/security/make-pki.sh [--test] [--days N] DIR
#   DIR            output folder (created; must not hold a PKI already)
#   --days N       validity of the identity certificates and permissions (default 365)
#   --test         also the test-only files under DIR/test/ (see below)
#
# DIR layout (what `dds.security.dir: DIR` / `--secure DIR` expect; <id> is the participant's
# identity, by default the service's name):
#   ca.pem               identity CA and permissions CA certificate (public)
#   private/ca.key       the CA's private key (signs identities and documents; keep offline)
#   governance.xml/.p7s  domain governance (signed)
#   <id>/cert.pem        identity certificate, subject CN=<id>,O=ftwire
#   <id>/key.pem         its private key (mode 600)
#   <id>/permissions.xml/.p7s   its grant (signed)
# Identities: ftwire-sim ftwire-sensing ftwire-shape ftwire-identify ftwire-plan ftwire-arm
# ftwire-operator (the `ftwire` CLI).
#
# --test adds, for tests/integration/security:
#   test/observer/       a valid identity (this CA) that may only read rt/wire/ft and health
#   test/foreign-ca.pem  a second, unrelated CA (and test/private/foreign-ca.key)
#   test/impostor/       CN=ftwire-operator,O=ftwire issued by the foreign CA
#   test/forged/         governance and permissions signed by the foreign CA: access control off,
#                        and a grant of every topic to ftwire-observer
set -euo pipefail

usage() { sed -n '6,9p' "$0" >&2; exit 2; }
days=365
test_files=0
dir=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --days) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -gt 0 ]] || usage; days="$2"; shift 2 ;;
    --test) test_files=1; shift ;;
    -h | --help) sed -n '2,29p' "$0"; exit 0 ;;
    -*) echo "make-pki: unknown option '$1'" >&2; usage ;;
    *) [[ -z "$dir" ]] || usage; dir="$1"; shift ;;
  esac
done
[[ -n "$dir" ]] || usage
command -v openssl >/dev/null || { echo "make-pki: openssl not found (bash deploy/install-deps.sh)" >&2; exit 1; }
if [[ -e "$dir/ca.pem" ]]; then
  echo "make-pki: $dir already holds a PKI (ca.pem); remove it or pick another folder" >&2
  exit 1
fi
mkdir -p "$dir/private"
chmod 700 "$dir/private"
umask 077

# ------------------------------------------------------------------ who may do what
# Topic names as in common/dds/include/ftwire/dds/topics.hpp (ROS 2 prefix rt/). Least privilege:
# each identity publishes and subscribes exactly what its process does (services/*/ start()).
# Gripper commands: published by ftwire-arm and by the operator (`ftwire identify --excite`),
# read only by the robot (ftwire-sim stands in for it). Task requests: published only by the
# operator, read only by ftwire-arm.
T=rt/wire
declare -A PUB SUB
PUB[ftwire-sim]="$T/ft_raw $T/markers $T/arm_state $T/sim/truth $T/events $T/service/reply $T/health"
SUB[ftwire-sim]="$T/gripper_command $T/scene $T/service/command"
PUB[ftwire-sensing]="$T/ft $T/events $T/service/reply $T/health"
SUB[ftwire-sensing]="$T/ft_raw $T/arm_state $T/service/command"
PUB[ftwire-shape]="$T/shape $T/shape_marker $T/model_residual $T/events $T/health"
SUB[ftwire-shape]="$T/ft $T/params $T/arm_state"
PUB[ftwire-identify]="$T/params $T/service/reply $T/health"
SUB[ftwire-identify]="$T/ft $T/arm_state $T/service/command"
PUB[ftwire-plan]="$T/plan/result $T/health"
SUB[ftwire-plan]="$T/plan/request $T/scene $T/params"
PUB[ftwire-arm]="$T/gripper_command $T/task/status $T/health"
SUB[ftwire-arm]="$T/task/request $T/ft $T/arm_state $T/params $T/events"
PUB[ftwire-operator]="$T/task/request $T/gripper_command $T/scene $T/plan/request $T/service/command"
SUB[ftwire-operator]="$T/health $T/ft $T/arm_state $T/sim/truth $T/shape $T/params $T/task/status $T/events
                      $T/plan/result $T/service/reply"
IDENTITIES="ftwire-sim ftwire-sensing ftwire-shape ftwire-identify ftwire-plan ftwire-arm ftwire-operator"
PUB[ftwire-observer]=""
SUB[ftwire-observer]="$T/ft $T/health"

# ------------------------------------------------------------------ helpers
# new_ca NAME KEY CERT: a self-signed EC P-256 CA, 10 years.
new_ca() {
  openssl req -x509 -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -days 3650 \
    -subj "/O=ftwire/CN=$1" -keyout "$2" -out "$3" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    2>/dev/null
}

# new_identity CN OUTDIR CA_CERT CA_KEY: EC P-256 key and certificate CN=<CN>,O=ftwire.
new_identity() {
  local cn="$1" out="$2" ca="$3" cakey="$4" ext
  mkdir -p "$out"
  openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 \
    -subj "/O=ftwire/CN=$cn" -keyout "$out/key.pem" -out "$out/req.pem" 2>/dev/null
  ext="$(mktemp)"
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$ext"
  openssl x509 -req -in "$out/req.pem" -CA "$ca" -CAkey "$cakey" -CAcreateserial -days "$days" -sha256 \
    -extfile "$ext" -out "$out/cert.pem" 2>/dev/null
  rm -f "$out/req.pem" "$ext"
  chmod 600 "$out/key.pem"
  chmod 644 "$out/cert.pem"
}

# sign IN OUT CA_CERT CA_KEY: S/MIME signature (clear text) as Fast DDS reads it.
sign() {
  openssl smime -sign -text -in "$1" -out "$2" -signer "$3" -inkey "$4"
  chmod 644 "$1" "$2"
}

topics_xml() {  # topics_xml "t1 t2 ...": one <topic> per name
  local t
  for t in $1; do printf '            <topic>%s</topic>\n' "$t"; done
}

# permissions_xml CN PUB SUB: one grant, DENY by default, all ftwire domains (0..232).
permissions_xml() {
  local now until
  now="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
  until="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$1">
      <subject_name>CN=$1,O=ftwire</subject_name>
      <validity><not_before>$now</not_before><not_after>$until</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
EOF
  if [[ -n "$2" ]]; then
    printf '        <publish>\n          <topics>\n%s\n          </topics>\n        </publish>\n' "$(topics_xml "$2")"
  fi
  if [[ -n "$3" ]]; then
    printf '        <subscribe>\n          <topics>\n%s\n          </topics>\n        </subscribe>\n' "$(topics_xml "$3")"
  fi
  cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

# governance_xml PROTECT: PROTECT=1 the ftwire governance; 0 the forged one (nothing protected,
# unauthenticated participants allowed).
governance_xml() {
  local unauth=false join=true kind=ENCRYPT rtps=SIGN access=true
  if [[ "$1" == 0 ]]; then unauth=true join=false kind=NONE rtps=NONE access=false; fi
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>$unauth</allow_unauthenticated_participants>
      <enable_join_access_control>$join</enable_join_access_control>
      <discovery_protection_kind>$kind</discovery_protection_kind>
      <liveliness_protection_kind>$kind</liveliness_protection_kind>
      <rtps_protection_kind>$rtps</rtps_protection_kind>
      <topic_access_rules>
EOF
  local expr
  # ftwire's streams, commands and replies; ROS 2 request/reply prefixes; then everything else.
  for expr in "rt/wire/*" "rt/arm/*" "rq/*" "rr/*" "*"; do
    cat <<EOF
        <topic_rule>
          <topic_expression>$expr</topic_expression>
          <enable_discovery_protection>$access</enable_discovery_protection>
          <enable_liveliness_protection>$access</enable_liveliness_protection>
          <enable_read_access_control>$access</enable_read_access_control>
          <enable_write_access_control>$access</enable_write_access_control>
          <metadata_protection_kind>$kind</metadata_protection_kind>
          <data_protection_kind>$kind</data_protection_kind>
        </topic_rule>
EOF
  done
  cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
}

# ------------------------------------------------------------------ the ftwire PKI
CA="$dir/ca.pem"
CAKEY="$dir/private/ca.key"
new_ca "ftwire CA" "$CAKEY" "$CA"
chmod 644 "$CA"
governance_xml 1 >"$dir/governance.xml"
sign "$dir/governance.xml" "$dir/governance.p7s" "$CA" "$CAKEY"
for id in $IDENTITIES; do
  new_identity "$id" "$dir/$id" "$CA" "$CAKEY"
  permissions_xml "$id" "${PUB[$id]}" "${SUB[$id]}" >"$dir/$id/permissions.xml"
  sign "$dir/$id/permissions.xml" "$dir/$id/permissions.p7s" "$CA" "$CAKEY"
done

if [[ "$test_files" == 1 ]]; then
  t="$dir/test"
  mkdir -p "$t/private" "$t/forged"
  new_identity ftwire-observer "$t/observer" "$CA" "$CAKEY"
  permissions_xml ftwire-observer "${PUB[ftwire-observer]}" "${SUB[ftwire-observer]}" >"$t/observer/permissions.xml"
  sign "$t/observer/permissions.xml" "$t/observer/permissions.p7s" "$CA" "$CAKEY"
  new_ca "foreign CA" "$t/private/foreign-ca.key" "$t/foreign-ca.pem"
  chmod 644 "$t/foreign-ca.pem"
  new_identity ftwire-operator "$t/impostor" "$t/foreign-ca.pem" "$t/private/foreign-ca.key"
  governance_xml 0 >"$t/forged/governance.xml"
  sign "$t/forged/governance.xml" "$t/forged/governance.p7s" "$t/foreign-ca.pem" "$t/private/foreign-ca.key"
  permissions_xml ftwire-observer "rt/wire/* rt/*" "rt/wire/* rt/*" >"$t/forged/permissions.xml"
  sign "$t/forged/permissions.xml" "$t/forged/permissions.p7s" "$t/foreign-ca.pem" "$t/private/foreign-ca.key"
fi
rm -f "$dir"/*.srl "$dir"/test/*.srl
echo "make-pki: ftwire PKI in $dir ($(echo $IDENTITIES | wc -w) identities$([[ $test_files == 1 ]] && echo ', test files'))"
