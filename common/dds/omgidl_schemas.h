#pragma once
// The wire types' IDL as self-contained `omgidl` schema text (common.idl inlined), embedded
// in MCAP logs so standard tools can decode the CDR messages.
namespace comap::dds {

const char* scan_omgidl_schema();
const char* status_omgidl_schema();
const char* task_omgidl_schema();
const char* landmark_omgidl_schema();
const char* map_omgidl_schema();
const char* stereo_omgidl_schema();

}  // namespace comap::dds
