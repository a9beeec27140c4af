#!/usr/bin/env bash
# Makes the DDS Security files of a softloop system with OpenSSL: one certificate authority (it signs the identity
# certificates and the two policy documents), governance (what the domain protects) and permissions (what each
# identity may publish), and one folder per identity that a service takes as `--security DIR`:
#   OUT/ca/ca.pem, OUT/ca/ca_key.pem     the authority (keep ca_key.pem private: whoever has it can add identities)
#   OUT/governance.xml, OUT/permissions.xml   the policies as written; *.p7s are the signed copies DDS reads
#   OUT/<identity>/{identity_ca.pem, cert.pem, key.pem, permissions_ca.pem, governance.p7s, permissions.p7s}
# Usage: deploy/security/make-security.sh OUT [--days N] [--domains MIN-MAX]
# Identities and the topics each may publish (every identity may read every softloop topic), in every partition
# (each robot has its own, dds/robot_filter.hpp):
#   physics: Clock, RobotState     sensing: PoseMeasurement      controller, cmd, replay: TendonCommand
#   trainer: TendonCommand, ModelUpdate     planner: Setpoint     ping: Clock, StepAck (the floor measurement)
#   record, topic: nothing (observers)
#   every identity but the observers also publishes its lockstep Status and StepAck.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=${1:?usage: make-security.sh OUT [--days N] [--domains MIN-MAX]}
shift
days=3650
domains=0-232
while [ $# -gt 0 ]; do
  case $1 in
    --days) days=${2:?--days needs a number}; shift 2 ;;
    --domains) domains=${2:?--domains needs MIN-MAX}; shift 2 ;;
    *) echo "make-security.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[[ $days =~ ^[1-9][0-9]*$ ]] || { echo "make-security.sh: --days = '$days': must be a positive integer" >&2; exit 2; }
[[ $domains =~ ^([0-9]+)-([0-9]+)$ ]] && [ "${BASH_REMATCH[1]}" -le "${BASH_REMATCH[2]}" ] &&
  [ "${BASH_REMATCH[2]}" -le 232 ] || { echo "make-security.sh: --domains = '$domains': must be MIN-MAX within 0-232" >&2; exit 2; }
dmin=${BASH_REMATCH[1]} dmax=${BASH_REMATCH[2]}
command -v openssl >/dev/null || { echo "make-security.sh: openssl not found (deploy/install-deps.sh installs it)" >&2; exit 2; }

declare -A publishes=(
  [physics]="Clock RobotState Status StepAck"
  [sensing]="PoseMeasurement Status StepAck"
  [controller]="TendonCommand Status StepAck"
  [cmd]="TendonCommand Status StepAck"
  [replay]="TendonCommand Status StepAck"
  [trainer]="TendonCommand ModelUpdate Status StepAck"
  [planner]="Setpoint Status StepAck"
  [ping]="Clock StepAck"
  [record]=""
  [topic]=""
)

mkdir -p "$out/ca"
chmod 700 "$out/ca"
if [ ! -f "$out/ca/ca.pem" ]; then
  # ECDSA P-256 with SHA-256: what the builtin PKI-DH plugin verifies
  openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/ca_key.pem"
  openssl req -x509 -new -key "$out/ca/ca_key.pem" -sha256 -days "$days" -subj "/CN=softloop CA" \
    -out "$out/ca/ca.pem" 2>/dev/null
fi
now=$(date -u +%Y-%m-%dT%H:%M:%S)
until=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)

sed -e "s/@DMIN@/$dmin/; s/@DMAX@/$dmax/" "$here/governance.xml.in" > "$out/governance.xml"
{
  cat <<HEAD
<?xml version="1.0" encoding="utf-8"?>
<!-- Made by deploy/security/make-security.sh on $now UTC: who may publish which softloop topic. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
HEAD
  for id in $(printf '%s\n' "${!publishes[@]}" | sort); do
    echo "    <grant name=\"$id\">"
    echo "      <subject_name>CN=softloop-$id</subject_name>"
    echo "      <validity><not_before>$now</not_before><not_after>$until</not_after></validity>"
    echo "      <allow_rule>"
    echo "        <domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>"
    if [ -n "${publishes[$id]}" ]; then
      echo "        <publish><topics>"
      for t in ${publishes[$id]}; do echo "          <topic>softloop/$t</topic>"; done
      echo "        </topics><partitions><partition>*</partition></partitions></publish>"
    fi
    echo "        <subscribe><topics><topic>softloop/*</topic></topics><partitions><partition>*</partition></partitions></subscribe>"
    echo "      </allow_rule>"
    echo "      <default>DENY</default>"
    echo "    </grant>"
  done
  echo "  </permissions>"
  echo "</dds>"
} > "$out/permissions.xml"

for doc in governance permissions; do
  openssl smime -sign -in "$out/$doc.xml" -text -out "$out/$doc.p7s" -signer "$out/ca/ca.pem" \
    -inkey "$out/ca/ca_key.pem"
done

for id in "${!publishes[@]}"; do
  dir=$out/$id
  mkdir -p "$dir"
  chmod 700 "$dir"
  if [ ! -f "$dir/key.pem" ]; then
    openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  fi
  openssl req -new -key "$dir/key.pem" -subj "/CN=softloop-$id" -out "$dir/cert.csr" 2>/dev/null
  openssl x509 -req -in "$dir/cert.csr" -CA "$out/ca/ca.pem" -CAkey "$out/ca/ca_key.pem" -CAcreateserial \
    -days "$days" -sha256 -out "$dir/cert.pem" 2>/dev/null
  rm -f "$dir/cert.csr"
  cp "$out/ca/ca.pem" "$dir/identity_ca.pem"
  cp "$out/ca/ca.pem" "$dir/permissions_ca.pem"
  cp "$out/governance.p7s" "$out/permissions.p7s" "$dir/"
done
echo "make-security.sh: $out: authority, governance, permissions and ${#publishes[@]} identities (valid $days days)"
