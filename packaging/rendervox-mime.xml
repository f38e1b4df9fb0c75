<?xml version="1.0" encoding="UTF-8"?>
<!-- The file types RenderVox opens that shared-mime-info does not know (it has application/dicom,
     model/stl and model/obj). -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-rendervox-scene">
    <sub-class-of type="application/json"/>
    <comment>RenderVox scene</comment>
    <glob pattern="*.rvxscene"/>
  </mime-type>
  <mime-type type="image/x-nifti">
    <comment>NIfTI medical image volume</comment>
    <glob pattern="*.nii"/>
    <glob pattern="*.nii.gz" weight="60"/>
    <magic priority="50">
      <match type="string" offset="344" value="n+1\0"/>
      <match type="string" offset="344" value="ni1\0"/>
    </magic>
  </mime-type>
  <mime-type type="image/x-metaimage">
    <comment>MetaImage medical image volume</comment>
    <glob pattern="*.mha"/>
    <glob pattern="*.mhd"/>
  </mime-type>
  <mime-type type="model/x-off">
    <comment>OFF triangle mesh</comment>
    <glob pattern="*.off"/>
  </mime-type>
  <mime-type type="model/x-ply">
    <comment>PLY triangle mesh</comment>
    <glob pattern="*.ply"/>
    <magic priority="50"><match type="string" offset="0" value="ply"/></magic>
  </mime-type>
</mime-info>
