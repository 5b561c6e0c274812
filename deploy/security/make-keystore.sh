#!/usr/bin/env bash
# Creates the DDS-Security keystore of the Delta services (docs/security.md), with openssl.
#
#   deploy/security/make-keystore.sh [options] DIR                  create DIR (idempotent)
#   deploy/security/make-keystore.sh --reissue ROLE [options] DIR   new key + certificate of ROLE
#
# DIR gets:
#   ca/identity_ca.pem, ca/identity_ca.key         identity CA (signs the participants' certificates)
#   ca/permissions_ca.pem, ca/permissions_ca.key   permissions CA (signs governance and permissions)
#   governance.xml, governance.p7s                 payloads encrypted (plans, execution, all topics)
#   governance-sign.xml, governance-sign.p7s       the sign-only variant (--security-protection sign)
#   ROLE/key.pem, ROLE/cert.pem, ROLE/permissions.xml, ROLE/permissions.p7s   for each role:
#       planner kinematics executor simrobot worker operator (deltactl) monitor (read-only)
# Keys are mode 0600. The CA keys (ca/*.key) are only needed to issue and sign: keep them off the
# robot's machines (docs/security.md, "Keys").
#
# Options:
#   --force              recreate DIR's keystore (its known files only) even if it exists
#   --days N             validity of certificates and permissions (default 3650)
#   --org NAME           O= of every subject name (default Delta)
#   --reissue ROLE       rotate one identity: a new key and certificate (same subject name, so the
#                        permissions stay valid), signed by DIR's identity CA
#   --not-before TIME    with --reissue: validity start, openssl form YYYYMMDDHHMMSSZ (default now)
#   --not-after TIME     with --reissue: validity end, YYYYMMDDHHMMSSZ (default now + --days)
#
# A complete keystore is left as it is (exit 0, "nothing to do"); a folder holding anything else is
# refused unless --force. Exit 0 done, 1 openssl failed, 2 bad arguments or refused.
set -euo pipefail

roles=(planner kinematics executor simrobot worker operator monitor)

# Every topic of the system (common/dds/topics.hpp) and who may publish or subscribe to it: the
# permission table of docs/security.md. A new topic needs a line in each of the three tables.
P_REQ=delta/plan/request P_REP=delta/plan/reply P_PROG=delta/plan/progress P_CAN=delta/plan/cancel
K_REQ=delta/kinematics/request K_REP=delta/kinematics/reply
KH_REQ=delta/kinematics/hot/request KH_REP=delta/kinematics/hot/reply
O_TASK=delta/optim/task O_RES=delta/optim/result O_WORK=delta/optim/worker
E_REQ=delta/exec/request E_STAT=delta/exec/status E_STOP=delta/exec/stop
E_SET=delta/exec/setpoint E_STATE=delta/exec/state
B_OBJ=delta/belt/objects
all_topics="$P_REQ $P_REP $P_PROG $P_CAN $K_REQ $K_REP $KH_REQ $KH_REP $O_TASK $O_RES $O_WORK $E_REQ $E_STAT $E_STOP $E_SET $E_STATE $B_OBJ"

publishes() {
  case "$1" in
    operator) echo "$P_REQ $P_CAN $K_REQ $KH_REQ $E_REQ $E_STOP" ;;
    planner) echo "$P_REP $P_PROG $K_REQ $O_TASK" ;;
    kinematics) echo "$K_REP $KH_REP" ;;
    worker) echo "$O_RES $O_WORK" ;;
    executor) echo "$E_STAT $E_SET" ;;
    simrobot) echo "$E_STATE $B_OBJ" ;;  # and delta-belt, simulated cell hardware too
    monitor) echo "" ;;
  esac
}
subscribes() {
  case "$1" in
    operator) echo "$P_REP $P_PROG $K_REP $KH_REP $E_STAT $B_OBJ" ;;
    planner) echo "$P_REQ $P_CAN $K_REP $O_RES $O_WORK" ;;
    kinematics) echo "$K_REQ $KH_REQ" ;;
    worker) echo "$O_TASK" ;;
    executor) echo "$E_REQ $E_STOP $E_STATE" ;;
    simrobot) echo "$E_SET" ;;
    monitor) echo "$all_topics" ;;
  esac
}

die() { echo "make-keystore: $*" >&2; exit 2; }

force=0 days=3650 org=Delta reissue="" not_before="" not_after="" dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --force) force=1; shift ;;
    --days) days="${2:?--days needs a value}"; shift 2 ;;
    --org) org="${2:?--org needs a value}"; shift 2 ;;
    --reissue) reissue="${2:?--reissue needs a role}"; shift 2 ;;
    --not-before) not_before="${2:?--not-before needs a value}"; shift 2 ;;
    --not-after) not_after="${2:?--not-after needs a value}"; shift 2 ;;
    -h|--help) sed -n '2,29p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [ -z "$dir" ] || die "one folder only (got '$dir' and '$1')"; dir="$1"; shift ;;
  esac
done
[ -n "$dir" ] || die "missing DIR (see --help)"
[[ "$days" =~ ^[0-9]+$ ]] && [ "$days" -ge 1 ] && [ "$days" -le 36500 ] || die "--days = '$days': expected an integer in [1, 36500]"
[[ "$org" =~ ^[A-Za-z0-9\ ._-]+$ ]] || die "--org = '$org': expected letters, digits, space, . _ -"
for t in "$not_before" "$not_after"; do
  [ -z "$t" ] || [[ "$t" =~ ^[0-9]{14}Z$ ]] || die "--not-before/--not-after = '$t': expected YYYYMMDDHHMMSSZ"
done
if [ -n "$reissue" ]; then
  [[ " ${roles[*]} " == *" $reissue "* ]] || die "--reissue = '$reissue': expected one of ${roles[*]}"
elif [ -n "$not_before$not_after" ]; then
  die "--not-before/--not-after only go with --reissue"
fi
command -v openssl > /dev/null || die "openssl not found (deploy/install-deps.sh installs it)"

umask 077
ssl() {  # openssl with its output kept for the error message
  local out
  if ! out="$(openssl "$@" 2>&1)"; then
    echo "make-keystore: openssl $1 failed: $out" >&2
    exit 1
  fi
}

# The keystore's files, relative to DIR.
known_files() {
  echo ca/identity_ca.pem ca/identity_ca.key ca/permissions_ca.pem ca/permissions_ca.key
  echo governance.xml governance.p7s governance-sign.xml governance-sign.p7s
  for r in "${roles[@]}"; do echo "$r/key.pem $r/cert.pem $r/permissions.xml $r/permissions.p7s"; done
}
complete() {
  for f in $(known_files); do [ -s "$dir/$f" ] || return 1; done
}

subject_of() { echo "/O=$org/CN=$1"; }
rfc2253_of() { openssl x509 -in "$1" -noout -subject -nameopt RFC2253 | sed 's/^subject=//'; }

new_key() { ssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1"; chmod 600 "$1"; }

new_ca() {  # name, CN
  new_key "$dir/ca/$1.key"
  ssl req -x509 -new -key "$dir/ca/$1.key" -subj "/O=$org/CN=$2" -days "$days" -sha256 \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign" \
    -out "$dir/ca/$1.pem"
  chmod 644 "$dir/ca/$1.pem"
}

issue() {  # role [not_before not_after]: key + certificate signed by the identity CA
  local role="$1" start="${2:-}" end="${3:-}" tmp
  tmp="$(mktemp -d)"
  mkdir -p "$dir/$role"
  new_key "$tmp/key.pem"
  ssl req -new -key "$tmp/key.pem" -subj "$(subject_of "$role")" -out "$tmp/req.csr"
  : > "$tmp/index.txt"
  openssl rand -hex 16 > "$tmp/serial"
  cat > "$tmp/ca.cnf" << EOF
[ ca ]
default_ca = delta
[ delta ]
database = $tmp/index.txt
serial = $tmp/serial
new_certs_dir = $tmp
default_md = sha256
default_days = $days
policy = any
unique_subject = no
[ any ]
organizationName = supplied
commonName = supplied
[ leaf ]
basicConstraints = critical,CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
EOF
  local dates=()
  [ -n "$start" ] && dates+=(-startdate "$start")
  [ -n "$end" ] && dates+=(-enddate "$end")
  ssl ca -batch -config "$tmp/ca.cnf" -cert "$dir/ca/identity_ca.pem" -keyfile "$dir/ca/identity_ca.key" \
    -notext -preserveDN -extensions leaf "${dates[@]}" -in "$tmp/req.csr" -out "$tmp/cert.pem"
  mv -f "$tmp/key.pem" "$dir/$role/key.pem"
  mv -f "$tmp/cert.pem" "$dir/$role/cert.pem"
  chmod 600 "$dir/$role/key.pem"
  chmod 644 "$dir/$role/cert.pem"
  rm -rf "$tmp"
}

sign() {  # xml -> p7s, signed by the permissions CA
  ssl smime -sign -in "$1" -text -out "${1%.xml}.p7s" -signer "$dir/ca/permissions_ca.pem" \
    -inkey "$dir/ca/permissions_ca.key"
  chmod 644 "$1" "${1%.xml}.p7s"
}

governance() {  # file, protection of payloads and discovery (ENCRYPT or SIGN)
  local kind="$2"
  {
    cat << EOF
<?xml version="1.0" encoding="utf-8"?>
<!-- Delta services, DDS-Security governance (docs/security.md). Generated by make-keystore.sh. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$kind</discovery_protection_kind>
      <liveliness_protection_kind>$kind</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
    # One rule per topic group (first match wins); the last one catches any other topic, so that a
    # topic added to the system without a rule here still gets the strictest protection.
    for expr in 'delta/exec/*' 'delta/plan/*' 'delta/kinematics/*' 'delta/optim/*' '*'; do
      cat << EOF
        <topic_rule>
          <topic_expression>$expr</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>$kind</data_protection_kind>
        </topic_rule>
EOF
    done
    cat << EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  } > "$1"
}

topics_xml() {  # element, topics...
  local el="$1"
  shift
  [ $# -gt 0 ] || return 0
  echo "        <$el>"
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
  echo "        </$el>"
}

permissions() {  # role
  local role="$1" sn start end
  sn="$(rfc2253_of "$dir/$role/cert.pem")"
  start="$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')"
  end="$(date -u +%Y-%m-%dT%H:%M:%S -d "+$days days")"
  # shellcheck disable=SC2046
  {
    cat << EOF
<?xml version="1.0" encoding="utf-8"?>
<!-- Delta services, DDS-Security permissions of role $role (docs/security.md). Generated by make-keystore.sh. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="delta-$role">
      <subject_name>$sn</subject_name>
      <validity>
        <not_before>$start</not_before>
        <not_after>$end</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
EOF
    topics_xml publish $(publishes "$role")
    topics_xml subscribe $(subscribes "$role")
    cat << EOF
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
  } > "$dir/$role/permissions.xml"
  sign "$dir/$role/permissions.xml"
}

if [ -n "$reissue" ]; then
  complete || die "'$dir' is not a complete keystore (create it first)"
  [ -s "$dir/ca/identity_ca.key" ] || die "'$dir/ca/identity_ca.key' is missing: reissue where the CA key is"
  issue "$reissue" "$not_before" "$not_after"
  echo "make-keystore: reissued $reissue in $dir: $(rfc2253_of "$dir/$reissue/cert.pem"), $(openssl x509 -in "$dir/$reissue/cert.pem" -noout -enddate)"
  exit 0
fi

if [ -d "$dir" ] && [ -n "$(ls -A "$dir" 2> /dev/null)" ] && [ "$force" -eq 0 ]; then
  if complete; then
    echo "make-keystore: $dir is a complete keystore: nothing to do (--force recreates it)"
    exit 0
  fi
  die "'$dir' is not empty and not a complete keystore: refusing to overwrite it (--force recreates it)"
fi
if [ "$force" -eq 1 ]; then
  for f in $(known_files); do rm -f "$dir/$f"; done
fi

mkdir -p "$dir/ca"
chmod 700 "$dir" "$dir/ca"
new_ca identity_ca "Delta Identity CA"
new_ca permissions_ca "Delta Permissions CA"
governance "$dir/governance.xml" ENCRYPT
governance "$dir/governance-sign.xml" SIGN
sign "$dir/governance.xml"
sign "$dir/governance-sign.xml"
for r in "${roles[@]}"; do
  issue "$r"
  permissions "$r"
done
echo "make-keystore: created $dir (roles: ${roles[*]}; certificates valid $days days)"
