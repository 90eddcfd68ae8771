#!/usr/bin/env bash
# SilentSwarm's DDS Security material (Fast DDS 2.9 builtin plugins: PKI-DH, Access-Permissions,
# AES-GCM-GMAC), made with openssl:
#
#   identity_ca.{key,pem}      signs every participant's certificate (who you are)
#   permissions_ca.{key,pem}   signs the governance and every permissions document (what you may do).
#                              A CA of its own: with one CA for both, an identity certificate could
#                              pass for a permissions signer (a known weakness of 2.9.1's checks).
#   governance.smime           discovery, liveliness and every swarm/* and sim/* topic protected:
#                              read and write access control, data and metadata encrypted
#   <identity>.{key,pem,smime} one per participant: drone-<ids>, positioning, formation, observer,
#                              recorder (see roles below)
#
# Roles (the permissions; everything not allowed is denied):
#   drone-<ids>   publishes swarm/bearing_measurement, swarm/emitter_announcement, swarm/imu_state and,
#                 simulated, sim/ground_truth and sim/emission, in its own partitions drone-<id> only
#                 (how a sample is bound to its writer: see docs/operations.md, "Security"); reads
#                 swarm/emitter_schedule, swarm/motion_commands and sim/emission
#   positioning   publishes swarm/position_estimates; reads the schedule, announcements, measurements
#   formation     publishes the schedule, swarm/motion_commands, swarm/formation_status; reads the
#                 estimates, announcements, swarm/imu_state
#   observer      reads every swarm/* topic (swarmctl status, echo, observe), writes nothing
#   recorder      reads every swarm/* and sim/* topic (swarmctl record, swarmctl run's scorer)
# With --hardware (real drones, no simulator) nobody may write or read sim/*: the drones publish
# only what their sensors and airframes give, and the recorder reads swarm/* only.
#
# Usage: make-pki.sh --dir DIR [--drones N] [--per-process K] [--process A[-B]]... [--days D]
#                    [--not-before YYYYMMDDHHMMSSZ] [--not-after YYYYMMDDHHMMSSZ] [--identity NAME]...
#   --drones N        drone identities for drones 0..N-1 (default 10)
#   --per-process K   K drones per identity (drone-0-9, drone-10-19, ...), as `swarmctl run
#                     --drones-per-process K` starts them (default 1: drone-0, drone-1, ...)
#   --process A[-B]   instead of --drones/--per-process: one identity per drone process, of drones
#                     A..B (repeatable; drone-A or drone-A-B), for formations whose ids do not
#                     start at 0 (`swarmctl run --secure` passes the groups it starts)
#   --days D          validity of certificates and grants from now (default 365)
#   --not-before/--not-after  explicit validity of the participants' certificates (openssl ca
#                     dates), e.g. an expired one for a test
#   --identity NAME   only (re)issue these identities (repeatable); default: all of the roles
#   --hardware        a PKI for real drones: no sim/* rights in any permissions document
# Idempotent: the CAs and existing keys and certificates are kept; the governance and permissions
# documents are written again (cheap, and they follow --drones). Nothing here leaves DIR.
set -euo pipefail

dir="" drones=10 per=1 days=365 not_before="" not_after="" hardware=0
only=()
processes=()
while (($#)); do
  case "$1" in
    --dir) dir="$2"; shift 2 ;;
    --drones) drones="$2"; shift 2 ;;
    --per-process) per="$2"; shift 2 ;;
    --process) [[ $2 =~ ^[0-9]+(-[0-9]+)?$ ]] || { echo "make-pki.sh: --process takes A or A-B (drone ids), not '$2'" >&2; exit 2; }
               processes+=("$2"); shift 2 ;;
    --days) days="$2"; shift 2 ;;
    --not-before) not_before="$2"; shift 2 ;;
    --not-after) not_after="$2"; shift 2 ;;
    --identity) only+=("$2"); shift 2 ;;
    --hardware) hardware=1; shift ;;
    -h|--help) sed -n '2,41p' "$0"; exit 0 ;;
    *) echo "make-pki.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ -n $dir ]] || { echo "make-pki.sh: --dir DIR is required" >&2; exit 2; }
[[ $drones =~ ^[0-9]+$ && $per =~ ^[1-9][0-9]*$ && $days =~ ^[1-9][0-9]*$ ]] || { echo "make-pki.sh: --drones, --per-process and --days take whole numbers" >&2; exit 2; }
command -v openssl >/dev/null || { echo "make-pki.sh: openssl is missing (apt-get install openssl)" >&2; exit 1; }
mkdir -p "$dir"
cd "$dir"
umask 077

readonly ORG="SilentSwarm"
# Domains 0..230: the DDS Security specification's range, and all Cyclone DDS 0.10 accepts in a
# governance or permissions document (a 231 there makes it refuse the whole file, code 137/138).
readonly MAX_DOMAIN=230
# Grant validity (the permissions' own dates, UTC), from a day ago (clocks of hosts differ) for --days.
# (Fast DDS compares the grant's subject_name with the certificate's subject in RFC 2253 order,
# the last RDN first: CN=...,O=...; Cyclone DDS splits it at the commas and compares exactly, so no
# space after them.)
grant_from=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)
grant_until=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

# A CA: key (EC P-256) and self-signed certificate, and an `openssl ca` database of its own.
make_ca() {   # make_ca NAME "Common Name"
  local name=$1 cn=$2
  mkdir -p "ca-$name"
  [[ -f "ca-$name/index.txt" ]] || : > "ca-$name/index.txt"
  [[ -f "ca-$name/serial" ]] || echo 1000 > "ca-$name/serial"
  cat > "ca-$name/openssl.cnf" <<EOF
[ ca ]
default_ca = this_ca
[ this_ca ]
dir = ca-$name
database = \$dir/index.txt
serial = \$dir/serial
new_certs_dir = \$dir
certificate = ${name}_ca.pem
private_key = ${name}_ca.key
default_md = sha256
default_days = $days
policy = any
unique_subject = no
copy_extensions = none
x509_extensions = leaf
[ any ]
organizationName = supplied
commonName = supplied
[ leaf ]
basicConstraints = CA:FALSE
keyUsage = digitalSignature, keyAgreement
EOF
  if [[ ! -f "${name}_ca.key" || ! -f "${name}_ca.pem" ]]; then
    openssl ecparam -name prime256v1 -genkey -noout -out "${name}_ca.key"
    openssl req -new -x509 -key "${name}_ca.key" -out "${name}_ca.pem" -days $((days + 1)) -sha256 \
      -subj "/O=$ORG/CN=$cn" -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" 2>/dev/null
  fi
}

# A participant's key and certificate (signed by the identity CA).
make_identity() {   # make_identity NAME
  local name=$1
  [[ -f "$name.key" ]] || openssl ecparam -name prime256v1 -genkey -noout -out "$name.key"
  if [[ ! -f "$name.pem" || -n $not_before || -n $not_after ]]; then
    openssl req -new -key "$name.key" -out "$name.csr" -subj "/O=$ORG/CN=$name" 2>/dev/null
    local dates=()
    [[ -n $not_before ]] && dates+=(-startdate "$not_before")
    [[ -n $not_after ]] && dates+=(-enddate "$not_after")
    openssl ca -batch -config ca-identity/openssl.cnf -in "$name.csr" -out "$name.pem" -notext "${dates[@]}" 2>/dev/null \
      || { echo "make-pki.sh: openssl ca refused to sign $name" >&2; exit 1; }
    rm -f "$name.csr"
  fi
}

sign() {   # sign FILE.xml → FILE.smime (S/MIME, clear text, signed by the permissions CA)
  openssl smime -sign -in "$1.xml" -text -out "$1.smime" -signer permissions_ca.pem -inkey permissions_ca.key
}

topics_xml() { local t; for t in "$@"; do printf '          <topic>%s</topic>\n' "$t"; done; }
partitions_xml() { local p; for p in "$@"; do printf '          <partition>%s</partition>\n' "$p"; done; }

# permissions NAME "publish topics" "publish partitions" "subscribe topics" — readers subscribe in
# every partition ("*"): writers each have their own (see docs/operations.md, "Security").
permissions() {
  local name=$1 pub=$2 pub_parts=$3 sub=$4
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name,O=$ORG</subject_name>
      <validity>
        <not_before>$grant_from</not_before>
        <not_after>$grant_until</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>$MAX_DOMAIN</max></id_range></domains>
EOF
    if [[ -n $pub ]]; then
      echo "        <publish>"
      echo "          <topics>"; topics_xml $pub | sed 's/^/  /'; echo "          </topics>"
      echo "          <partitions>"; partitions_xml $pub_parts | sed 's/^/  /'; echo "          </partitions>"
      echo "        </publish>"
    fi
    if [[ -n $sub ]]; then
      echo "        <subscribe>"
      echo "          <topics>"; topics_xml $sub | sed 's/^/  /'; echo "          </topics>"
      echo "          <partitions>"; partitions_xml '*' | sed 's/^/  /'; echo "          </partitions>"
      echo "        </subscribe>"
    fi
    cat <<EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } > "$name.xml"
  sign "$name"
}

governance() {
  cat > governance.xml <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>$MAX_DOMAIN</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
  local t
  for t in 'swarm/*' 'sim/*'; do
    cat >> governance.xml <<EOF
        <topic_rule>
          <topic_expression>$t</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
EOF
  done
  cat >> governance.xml <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  sign governance
}

wanted() { ((${#only[@]} == 0)) && return 0; local n; for n in "${only[@]}"; do [[ $n == "$1" ]] && return 0; done; return 1; }

make_ca identity "SilentSwarm identity CA"
make_ca permissions "SilentSwarm permissions CA"
governance

# The simulator's topics: a simulated drone publishes its truth and its signal, and hears the others'.
if ((hardware)); then SIM_PUB="" SIM_SUB="" SIM_READ=""; else SIM_PUB="sim/ground_truth sim/emission" SIM_SUB="sim/emission" SIM_READ="sim/ground_truth sim/emission"; fi
readonly DRONE_PUB="swarm/bearing_measurement swarm/emitter_announcement swarm/imu_state${SIM_PUB:+ $SIM_PUB}"
readonly DRONE_SUB="swarm/emitter_schedule swarm/motion_commands${SIM_SUB:+ $SIM_SUB}"
readonly ALL_SWARM="swarm/emitter_schedule swarm/emitter_announcement swarm/bearing_measurement swarm/position_estimates swarm/motion_commands swarm/imu_state swarm/formation_status"

issue() {   # issue NAME "pub" "pub partitions" "sub"
  wanted "$1" || return 0
  make_identity "$1"
  permissions "$@"
}

drone_process() {   # drone_process FIRST LAST: the identity of a process of drones FIRST..LAST
  local first=$1 last=$2 name parts="" id
  if ((first == last)); then name="drone-$first"; else name="drone-$first-$last"; fi
  for ((id = first; id <= last; ++id)); do parts+="drone-$id "; done
  issue "$name" "$DRONE_PUB" "$parts" "$DRONE_SUB"
}
if ((${#processes[@]})); then
  for spec in "${processes[@]}"; do
    first=${spec%-*} last=${spec#*-}
    ((first <= last)) || { echo "make-pki.sh: --process $spec: the range is empty" >&2; exit 2; }
    drone_process "$first" "$last"
  done
else
  for ((first = 0; first < drones; first += per)); do
    drone_process "$first" $((first + per - 1 < drones - 1 ? first + per - 1 : drones - 1))
  done
fi
issue positioning "swarm/position_estimates" "positioning" "swarm/emitter_schedule swarm/emitter_announcement swarm/bearing_measurement"
issue formation "swarm/emitter_schedule swarm/motion_commands swarm/formation_status" "formation" \
  "swarm/position_estimates swarm/emitter_announcement swarm/imu_state"
issue observer "" "" "$ALL_SWARM"
issue recorder "" "" "$ALL_SWARM${SIM_READ:+ $SIM_READ}"
echo "make-pki.sh: PKI in $(pwd): identity and permissions CAs, governance, $(ls ./*.smime | grep -vc governance) identities"
