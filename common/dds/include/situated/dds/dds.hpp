#pragma once
// Everything of situated_dds.

#include "situated/dds/config.hpp"
#include "situated/dds/error.hpp"
#include "situated/dds/participant.hpp"
#include "situated/dds/qos.hpp"
#include "situated/dds/reader.hpp"
#include "situated/dds/security.hpp"
#include "situated/dds/serialized.hpp"
#include "situated/dds/shutdown.hpp"
#include "situated/dds/topic.hpp"
#include "situated/dds/waitset.hpp"
#include "situated/dds/writer.hpp"
