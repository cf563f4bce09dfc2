#ifndef MRSLAM_SERVICES_WEB_WEB_ASSETS_H_
#define MRSLAM_SERVICES_WEB_WEB_ASSETS_H_

// The page, its script and its style, compiled in from services/web/assets/ at build time
// (embed_assets.cmake), so that the service needs no files at run time and a base station
// without internet shows the view.

#include <string>
#include <vector>

namespace mrslam {

struct WebAsset {
  std::string path;  // URL path: "/", "/app.js", "/style.css"
  std::string content_type;
  std::string body;
};

const std::vector<WebAsset>& WebAssets();

}  // namespace mrslam

#endif  // MRSLAM_SERVICES_WEB_WEB_ASSETS_H_
