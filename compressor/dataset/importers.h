#pragma once
// Reading measured BTF data into the dataset layout (dataset.h):
//  - UTIA / Bonn image sets: a folder with one subfolder per view named tvTTT_pvPPP holding
//    one image per light named tlTTT_plPPP_tvTTT_pvPPP (PNG sRGB, linearised, or EXR/HDR;
//    '_', ' ' or nothing between the fields). The direction sets come from the names; every
//    view must have the same lights. An optional votf/ folder with tvTTT_pvPPP.exr per view
//    is taken as the VOTF.
//  - Bonn UBO2014 .btf files in the DFMF format (signature "!DFMF08FCR"), described in the
//    README.
// Every error names the file and what was expected.
#include <string>

#include "compressor/dataset/dataset.h"

namespace brt {

MesoDataset import_image_set(const std::string& folder);
MesoDataset import_dfmf(const std::string& path);

}  // namespace brt
