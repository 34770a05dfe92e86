#!/bin/sh
# The PKI of a secure comap domain (DDS Security), made with openssl:
#   make-identities.sh [--transport loopback|lan|unicast] [--domains MIN-MAX] DIR ROLE[:NAME]...
# The first run in DIR makes the team's CA (one EC prime256v1 key that signs the identities, the
# governance and the permissions) and the signed governance; every ROLE[:NAME] then gets
#   DIR/NAME.key.pem, NAME.cert.pem   its private key and identity certificate (CN=NAME)
#   DIR/NAME.permissions.p7s          what it may publish and read, signed by the CA
#   DIR/NAME.xml                      a Cyclone profile for --dds-profile: the transport profile
#                                     of deployments/cyclone plus deployments/secure/security.xml
# Roles (docs/architecture.md, "Deployments"):
#   master          publishes acks, map replies, landmarks, tasks; reads scans and status of
#                   every robot partition, map requests, stereo frames            (NAME: master)
#   slave:ROBOT_ID  publishes scans and status only in partition robot.ROBOT_ID; reads acks,
#                   landmarks, tasks                                            (NAME: ROBOT_ID)
#   query[:NAME]    publishes map requests, reads map replies                    (NAME: query)
#   camera[:NAME]   publishes stereo frames                                      (NAME: camera)
#   outsider:NAME   a valid identity whose permissions grant no comap topic (tests)
# Keep DIR private: it holds the CA's key. Give each host only its NAME.* files, ca.cert.pem
# and governance.p7s; never commit any of them.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
transport=loopback
domain_min=0
domain_max=230
while [ $# -gt 0 ]; do
  case "$1" in
    --transport) transport=$2; shift 2 ;;
    --domains) domain_min=${2%-*}; domain_max=${2#*-}; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --) shift; break ;;
    -*) echo "make-identities.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] || { echo "usage: make-identities.sh [--transport T] [--domains MIN-MAX] DIR ROLE[:NAME]..." >&2; exit 2; }
base="$here/../cyclone/$transport.xml"
[ -r "$base" ] || { echo "make-identities.sh: no transport profile '$base'" >&2; exit 2; }
dir=$1
shift
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
umask 077

not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%S)
domains="<domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>"

sign() {  # sign FILE.xml -> FILE.p7s (S/MIME, as DDS Security's builtin access control reads it)
  openssl smime -sign -in "$1" -text -out "$2" -signer "$dir/ca.cert.pem" -inkey "$dir/ca.key.pem"
}

if [ ! -f "$dir/ca.key.pem" ]; then
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 -days 3650 \
    -keyout "$dir/ca.key.pem" -out "$dir/ca.cert.pem" -subj "/O=comap/CN=comap CA" 2>/dev/null
  # Every comap topic: readers and writers need permission; data and submessages (the RTPS
  # headers of every sample, heartbeat and acknack) encrypted and authenticated; discovery of
  # endpoints and liveliness encrypted; nobody unauthenticated may join.
  cat > "$dir/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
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
XML
  sign "$dir/governance.xml" "$dir/governance.p7s"
fi

topics() { for t in "$@"; do printf '<topic>%s</topic>' "$t"; done; }
partitions() { printf '<partitions>'; for p in "$@"; do printf '<partition>%s</partition>' "$p"; done; printf '</partitions>'; }
rule() {  # rule publish|subscribe "TOPICS" ["PARTITIONS"]: no partitions = the default one only
  printf '<%s><topics>%s</topics>%s</%s>' "$1" "$2" "${3:-}" "$1"
}

issue() {  # issue NAME RULES
  name=$1
  rules=$2
  openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 \
    -keyout "$dir/$name.key.pem" -out "$dir/$name.csr" -subj "/O=comap/CN=$name" 2>/dev/null
  openssl x509 -req -sha256 -days 3650 -in "$dir/$name.csr" -CA "$dir/ca.cert.pem" \
    -CAkey "$dir/ca.key.pem" -CAcreateserial -out "$dir/$name.cert.pem" 2>/dev/null
  rm -f "$dir/$name.csr"
  cat > "$dir/$name.permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name,O=comap</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        $domains
        $rules
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$dir/$name.permissions.xml" "$dir/$name.permissions.p7s"
  # One file for --dds-profile: the transport's Domain settings, then the Security element
  # with this identity's paths filled in.
  security=$(sed -n '/<Security>/,/<\/Security>/p' "$here/security.xml" |
    sed -e "s|\${COMAP_SECURITY_DIR}|$dir|g" -e "s|\${COMAP_IDENTITY}|$name|g")
  {
    sed '/<\/Domain>/,$d' "$base"
    printf '%s\n' "$security"
    sed -n '/<\/Domain>/,$p' "$base"
  } > "$dir/$name.xml"
  chmod 644 "$dir/$name.cert.pem" "$dir/$name.permissions.p7s" "$dir/$name.xml"
  echo "$dir/$name.xml"
}

valid_name() {
  case "$1" in
    ''|*[!A-Za-z0-9_.-]*) echo "make-identities.sh: '$1' is not a robot id of [A-Za-z0-9_.-]" >&2; exit 2 ;;
  esac
}

for spec in "$@"; do
  role=${spec%%:*}
  name=${spec#*:}
  [ "$name" = "$spec" ] && name=$role
  valid_name "$name"
  case "$role" in
    master)
      issue "$name" "$(rule publish "$(topics comap/scan_ack comap/map_reply comap/landmarks comap/task)")$(rule subscribe "$(topics comap/scan comap/status)" "$(partitions '' 'robot.*')")$(rule subscribe "$(topics comap/map_request comap/stereo)")" ;;
    slave)
      [ "$name" != slave ] || { echo "make-identities.sh: slave needs its robot id (slave:ROBOT_ID)" >&2; exit 2; }
      issue "$name" "$(rule publish "$(topics comap/scan comap/status)" "$(partitions "robot.$name")")$(rule subscribe "$(topics comap/scan_ack comap/landmarks comap/task)")" ;;
    query)
      issue "$name" "$(rule publish "$(topics comap/map_request)")$(rule subscribe "$(topics comap/map_reply)")" ;;
    camera)
      issue "$name" "$(rule publish "$(topics comap/stereo)")" ;;
    outsider)
      issue "$name" "$(rule publish "$(topics comap/none)")$(rule subscribe "$(topics comap/none)")" ;;
    *) echo "make-identities.sh: unknown role '$role' (master, slave, query, camera, outsider)" >&2; exit 2 ;;
  esac
done
