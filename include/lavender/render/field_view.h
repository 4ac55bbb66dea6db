// One field seen by one camera, for callers that render a field without
// driving a run (lavender render and dataset, the render benchmark): its
// Scene and a View of it, made and destroyed together. A run's view is
// opened with the run (sim/open_run.h), on its cache's scenes.
#pragma once

#include "lavender/render/context.h"
#include "lavender/render/scene.h"
#include "lavender/render/view.h"

namespace lavender::render {

class FieldView {
 public:
  // Throws what Scene's constructor throws.
  FieldView(Context& context, const field::Field& field, const mesh::ModelMeshes& meshes,
            const RenderParams& params = {})
      : scene_(context, field, meshes, params), view_(scene_) {}

  View& view() { return view_; }
  const Scene& scene() const { return scene_; }

 private:
  Scene scene_;  // declared first: the view refers to it
  View view_;
};

}  // namespace lavender::render
