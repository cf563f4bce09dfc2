#!/usr/bin/env bash
# Makes the DDS Security keystore of mrslam from deploy/security/policy.txt, with
# Debian's openssl only: a project CA, one identity per row and host of the table
# (an EC P-256 key and a certificate "CN=<identity>.<host>,O=mrslam"), the governance
# document (authentication required, discovery, liveliness and data encrypted, messages
# signed) and each identity's permissions, all signed by the CA.
#
# Usage: deploy/security/make-keystore.sh OUT [--days N] [--policy FILE] [--new-ca]
#   OUT/ca.cert.pem, OUT/ca.key.pem        the CA (kept: a rerun re-issues identities
#                                          under the same CA; --new-ca replaces it)
#   OUT/enclaves/<host>/<identity>/         what a service's dds.security.enclave names:
#       identity_ca.cert.pem cert.pem key.pem permissions_ca.cert.pem
#       governance.p7s permissions.p7s     (the layout of ROS 2's SROS2 enclaves)
# --days N: how long identities and permissions are valid (default 365; the CA 10 years).
# Rotation and expiry: docs/security.md.
set -euo pipefail

die() { echo "make-keystore.sh: $*" >&2; exit 2; }

out="" days=365 policy="$(dirname "$0")/policy.txt" new_ca=0
while (($#)); do
  case $1 in
    --days) days=${2:?}; shift 2 ;;
    --policy) policy=${2:?}; shift 2 ;;
    --new-ca) new_ca=1; shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    -*) die "unknown option $1" ;;
    *) [[ -z $out ]] || die "one OUT folder only"; out=$1; shift ;;
  esac
done
[[ -n $out ]] || die "usage: make-keystore.sh OUT [--days N] [--policy FILE] [--new-ca]"
[[ $days =~ ^[0-9]+$ && $days -ge 1 ]] || die "--days must be a whole number >= 1, got $days"
[[ -r $policy ]] || die "cannot read the policy $policy"
command -v openssl >/dev/null || die "openssl is missing (apt-get install openssl)"

mkdir -p "$out"
umask 077
quiet() { "$@" >/dev/null 2>"$out/.openssl.err" || { cat "$out/.openssl.err" >&2; die "failed: $*"; }; }

if ((new_ca)) || [[ ! -f $out/ca.key.pem || ! -f $out/ca.cert.pem ]]; then
  quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$out/ca.key.pem"
  quiet openssl req -new -x509 -sha256 -days 3650 -key "$out/ca.key.pem" \
    -subj "/O=mrslam/CN=mrslam CA" -out "$out/ca.cert.pem"
fi

# A day back, so that a host whose clock is a little behind the signer's still accepts them.
not_before=$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
domains="<domains><id_range><min>0</min><max>230</max></id_range></domains>"

# Every topic, every domain a service can take (DdsOptions.domain_id <= 230).
cat >"$out/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
quiet openssl smime -sign -text -in "$out/governance.xml" -out "$out/governance.p7s" \
  -signer "$out/ca.cert.pem" -inkey "$out/ca.key.pem"

topics_xml() {  # "a,b" -> <topic>*mrslam/a</topic><topic>*mrslam/b</topic>
  local t xml=""
  IFS=, read -ra list <<<"$1"
  for t in "${list[@]}"; do xml+="<topic>*mrslam/$t</topic>"; done
  printf '%s' "$xml"
}

made=0
while read -r identity hosts publishes subscribes rest; do
  [[ -z $identity || $identity == \#* ]] && continue
  [[ -n $subscribes && -z $rest ]] || die "$policy: a row is 'identity hosts publishes subscribes': $identity"
  IFS=, read -ra host_list <<<"$hosts"
  for host in "${host_list[@]}"; do
    name="$identity.$host"
    dir="$out/enclaves/$host/$identity"
    mkdir -p "$dir"
    quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$dir/key.pem"
    quiet openssl req -new -sha256 -key "$dir/key.pem" -subj "/O=mrslam/CN=$name" \
      -out "$dir/cert.csr"
    quiet openssl x509 -req -sha256 -days "$days" -in "$dir/cert.csr" -CA "$out/ca.cert.pem" \
      -CAkey "$out/ca.key.pem" -set_serial "0x$(openssl rand -hex 8)" -out "$dir/cert.pem"
    rm -f "$dir/cert.csr"
    rules=""
    [[ $publishes != - ]] && rules+="<publish><topics>$(topics_xml "$publishes")</topics></publish>"
    [[ $subscribes != - ]] && rules+="<subscribe><topics>$(topics_xml "$subscribes")</topics></subscribe>"
    cat >"$dir/permissions.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name,O=mrslam</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        $domains
        $rules
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
    quiet openssl smime -sign -text -in "$dir/permissions.xml" -out "$dir/permissions.p7s" \
      -signer "$out/ca.cert.pem" -inkey "$out/ca.key.pem"
    cp "$out/ca.cert.pem" "$dir/identity_ca.cert.pem"
    cp "$out/ca.cert.pem" "$dir/permissions_ca.cert.pem"
    cp "$out/governance.p7s" "$dir/governance.p7s"
    made=$((made + 1))
  done
done <"$policy"
rm -f "$out/.openssl.err"
((made > 0)) || die "$policy names no identity"
echo "make-keystore.sh: $made identities in $out/enclaves, valid until $not_after UTC"
