// DDS Security (OMG DDS-Security 1.1 builtin plugins) turned on through vendor_xml only, for each
// vendor: a team CA, participant certificates, signed governance and permissions made with the
// openssl CLI in a temporary directory; two tacit-transport-peer processes on loopback.
//   - both peers with the team's certificates: every packet delivered;
//   - a peer without security, or with certificates of another CA (a foreign "bob"), is never
//     matched (allow_unauthenticated_participants = false, join access control on).
// Mixed-vendor secure pairs are not tested: Cyclone 0.10.2 and Fast DDS 2.9.1 fail the
// handshake in one direction (docs/reliability.md, "DDS Security").
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/temp_dir.hpp"
#include "dds_test_util.hpp"
#include "peer_process.hpp"

using namespace tacit;
using namespace std::chrono_literals;
using tacit::test::Peer;
using tacit::test::PeerArgs;
namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kBase = 50;  // domains 50..55

/// Makes two CAs ("team", "rogue"), each with its certificates and signed documents:
/// team: alice, bob; rogue: bob (a foreign participant claiming to be bob).
constexpr const char* kMakeCerts = R"SH(set -e
cd "$1"
Y=$(date -u +%Y)
for ca in team rogue; do
  mkdir -p $ca
  openssl ecparam -name prime256v1 -genkey -noout -out $ca/ca.key0
  openssl pkcs8 -topk8 -nocrypt -in $ca/ca.key0 -out $ca/ca.key
  openssl req -x509 -new -key $ca/ca.key -sha256 -days 3650 -subj "/C=DE/O=tacit/CN=$ca CA" -out $ca/ca.pem
  if [ $ca = team ]; then who="alice bob"; else who="bob"; fi
  grants=""
  for w in $who; do
    openssl ecparam -name prime256v1 -genkey -noout -out $ca/$w.key0
    openssl pkcs8 -topk8 -nocrypt -in $ca/$w.key0 -out $ca/$w.key
    openssl req -new -key $ca/$w.key -subj "/C=DE/O=tacit/CN=$w" -out $ca/$w.csr
    openssl x509 -req -in $ca/$w.csr -CA $ca/ca.pem -CAkey $ca/ca.key -CAcreateserial -days 3650 -sha256 -out $ca/$w.pem
    grants="$grants<grant name=\"$w\"><subject_name>CN=$w,O=tacit,C=DE</subject_name><validity><not_before>$((Y-1))-01-01T00:00:00</not_before><not_after>$((Y+10))-01-01T00:00:00</not_after></validity><allow_rule><domains><id_range><min>0</min><max>230</max></id_range></domains><publish><topics><topic>*</topic></topics></publish><subscribe><topics><topic>*</topic></topics></subscribe></allow_rule><default>DENY</default></grant>"
  done
  cat > $ca/governance.xml <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
<domain_access_rules><domain_rule>
<domains><id_range><min>0</min><max>230</max></id_range></domains>
<allow_unauthenticated_participants>false</allow_unauthenticated_participants>
<enable_join_access_control>true</enable_join_access_control>
<discovery_protection_kind>ENCRYPT</discovery_protection_kind>
<liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
<rtps_protection_kind>SIGN</rtps_protection_kind>
<topic_access_rules><topic_rule>
<topic_expression>*</topic_expression>
<enable_discovery_protection>true</enable_discovery_protection>
<enable_liveliness_protection>true</enable_liveliness_protection>
<enable_read_access_control>true</enable_read_access_control>
<enable_write_access_control>true</enable_write_access_control>
<metadata_protection_kind>ENCRYPT</metadata_protection_kind>
<data_protection_kind>ENCRYPT</data_protection_kind>
</topic_rule></topic_access_rules>
</domain_rule></domain_access_rules>
</dds>
EOF
  cat > $ca/permissions.xml <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
<permissions>$grants</permissions>
</dds>
EOF
  for doc in governance permissions; do
    openssl smime -sign -in $ca/$doc.xml -text -out $ca/$doc.p7s -signer $ca/ca.pem -inkey $ca/ca.key
  done
done
)SH";

using tacit::test::TempDir;

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  REQUIRE(out.good());
}

/// Runs kMakeCerts in `dir`; fails the test with the log when openssl is missing or fails.
void make_certificates(const fs::path& dir) {
  write_file(dir / "make_certs.sh", kMakeCerts);
  const std::string cmd = "sh '" + (dir / "make_certs.sh").string() + "' '" + dir.string() +
                          "' > '" + (dir / "make_certs.log").string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream log(dir / "make_certs.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  INFO("making certificates with the openssl CLI (Debian package openssl) failed:\n" << text);
  REQUIRE(rc == 0);
}

std::string file_uri(const fs::path& p) {
  return "file:" + p.string();
}

/// Cyclone DDS configuration: the backend's defaults (deploy/dds/cyclonedds.xml) + <Security>.
std::string cyclone_xml(const fs::path& ca_dir, const std::string& who) {
  const std::string lib = TACIT_CYCLONE_SECURITY_DIR;
  return R"(<?xml version="1.0" encoding="UTF-8" ?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface address="127.0.0.1" multicast="true"/></Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery><ParticipantIndex>none</ParticipantIndex></Discovery>
    <SharedMemory><Enable>false</Enable></SharedMemory>
    <Security>
      <Authentication>
        <Library path=")" +
         lib +
         R"(/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>)" +
         file_uri(ca_dir / "ca.pem") + R"(</IdentityCA>
        <IdentityCertificate>)" +
         file_uri(ca_dir / (who + ".pem")) + R"(</IdentityCertificate>
        <PrivateKey>)" +
         file_uri(ca_dir / (who + ".key")) + R"(</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path=")" +
         lib +
         R"(/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>)" +
         file_uri(ca_dir / "ca.pem") + R"(</PermissionsCA>
        <Governance>)" +
         file_uri(ca_dir / "governance.p7s") + R"(</Governance>
        <Permissions>)" +
         file_uri(ca_dir / "permissions.p7s") + R"(</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path=")" +
         lib +
         R"(/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
)";
}

/// Fast DDS profile: the backend's defaults (deploy/dds/fastdds.xml) + security properties.
std::string fastdds_xml(const fs::path& ca_dir, const std::string& who) {
  auto prop = [](const std::string& name, const std::string& value) {
    return "<property><name>" + name + "</name><value>" + value + "</value></property>\n";
  };
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
  const std::string acc = "dds.sec.access.builtin.Access-Permissions.";
  return R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>tacit_udpv4</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="tacit_participant">
    <rtps>
      <name>tacit</name>
      <useBuiltinTransports>false</useBuiltinTransports>
      <userTransports><transport_id>tacit_udpv4</transport_id></userTransports>
      <propertiesPolicy><properties>
)" + prop("dds.sec.auth.plugin", "builtin.PKI-DH") +
         prop(pki + "identity_ca", "file://" + (ca_dir / "ca.pem").string()) +
         prop(pki + "identity_certificate", "file://" + (ca_dir / (who + ".pem")).string()) +
         prop(pki + "private_key", "file://" + (ca_dir / (who + ".key")).string()) +
         prop("dds.sec.access.plugin", "builtin.Access-Permissions") +
         prop(acc + "permissions_ca", "file://" + (ca_dir / "ca.pem").string()) +
         prop(acc + "governance", "file://" + (ca_dir / "governance.p7s").string()) +
         prop(acc + "permissions", "file://" + (ca_dir / "permissions.p7s").string()) +
         prop("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC") +
         R"(      </properties></propertiesPolicy>
    </rtps>
  </participant>
</profiles>
)";
}

PeerArgs peer_args(const std::string& backend, std::uint32_t domain, const std::string& mode,
                   std::uint16_t sender, const std::string& vendor_xml, std::uint32_t timeout_ms) {
  PeerArgs a;
  a.transport = backend;
  a.domain = domain;
  a.mode = mode;
  a.team = 4;
  a.sender = sender;
  a.reliable = true;
  a.vendor_xml = vendor_xml;
  a.count = 20;
  a.size = 100;
  a.interval_us = 10000;
  a.timeout_ms = timeout_ms;
  return a;
}

void check_dds_security(const std::string& backend, std::uint32_t first_domain) {
  TempDir dir("ddssec");
  make_certificates(dir.path);
  const bool cyclone = backend == "cyclonedds";
  if (cyclone) {
    INFO("Cyclone's security plugins not found at configure time (TACIT_CYCLONE_SECURITY_DIR)");
    REQUIRE(fs::exists(fs::path(TACIT_CYCLONE_SECURITY_DIR) / "libdds_security_auth.so"));
  }
  auto config = [&](const std::string& ca, const std::string& who) {
    const fs::path p = dir.path / (backend + "-" + ca + "-" + who + ".xml");
    write_file(p, cyclone ? cyclone_xml(dir.path / ca, who) : fastdds_xml(dir.path / ca, who));
    return p.string();
  };
  const std::string alice = config("team", "alice");
  const std::string bob = config("team", "bob");
  const std::string rogue_bob = config("rogue", "bob");
  const std::uint32_t d_team = first_domain, d_plain = first_domain + 1, d_rogue = first_domain + 2;
  INFO(backend << ", domains " << d_team << ".." << d_rogue << ", files in " << dir.path);

  // All three pairs at once, each on its own domain. The rejected ones wait 8 s for a match.
  Peer rx(peer_args(backend, d_team, "count", 2, bob, 30000));
  Peer tx(peer_args(backend, d_team, "send", 1, alice, 30000));
  Peer plain_rx(peer_args(backend, d_plain, "count", 2, "", 8000));
  Peer plain_tx(peer_args(backend, d_plain, "send", 1, alice, 8000));
  Peer rogue_rx(peer_args(backend, d_rogue, "count", 2, rogue_bob, 8000));
  Peer rogue_tx(peer_args(backend, d_rogue, "send", 1, alice, 8000));
  for (Peer* p : {&rx, &tx, &plain_rx, &plain_tx, &rogue_rx, &rogue_tx}) {
    INFO(p->error());
    REQUIRE(p->ready());  // the participant (with its security plugins) was created
  }

  // The team: matched, every packet delivered intact.
  REQUIRE(tx.wait_for("SENT", 30000ms).has_value());
  const auto got = rx.stop_and_result(30000ms);
  INFO(rx.error() << got.dump());
  CHECK(got.value("received", 0) == 20);
  CHECK(got.value("bad_payloads", 1) == 0);
  tx.stop_and_result();

  // Without security, or with another CA's certificate: never matched.
  for (Peer* p : {&plain_tx, &plain_rx, &rogue_tx, &rogue_rx}) {
    CHECK_FALSE(p->wait_for("MATCHED", 20000ms).has_value());
    CHECK(p->error().find("timeout waiting for matched peers") != std::string::npos);
  }
}

}  // namespace

#if TACIT_TEST_CYCLONEDDS
TEST_CASE("DDS Security on cyclonedds admits the team and refuses others") {
  check_dds_security("cyclonedds", kBase);
}
#endif

#if TACIT_TEST_FASTDDS
TEST_CASE("DDS Security on fastdds admits the team and refuses others") {
  check_dds_security("fastdds", kBase + 3);
}
#endif
