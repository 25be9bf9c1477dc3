// The authenticated-frame test vector of docs/protocol.md ("Authenticated frames"), made with
// Python's hmac module: the glove's signer and the console's checker must both reproduce it.
#pragma once

#include <cstdint>

namespace g2u::test {

inline constexpr const char* kVectorKey = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";
inline constexpr std::uint32_t kVectorBoot = 7;
inline constexpr const char* kVectorFrame =
    R"({"v":1,"glove":"G2U-01","seq":1234,"t_us":123456789,"imu":{"wrist":{"acc":[0.01,-0.02,1.0],"gyr":[0.3,-0.1,0.0]}},"btn":0})";
inline constexpr const char* kVectorSigned =
    R"({"v":1,"glove":"G2U-01","seq":1234,"t_us":123456789,"imu":{"wrist":{"acc":[0.01,-0.02,1.0],"gyr":[0.3,-0.1,0.0]}},"btn":0,"boot":7,"mac":"b3f02df489514f54848a61430483a605"})";

}  // namespace g2u::test
