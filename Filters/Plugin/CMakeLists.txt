paraview_add_plugin(RadGather
  VERSION            "${PROJECT_VERSION}"
  MODULES            RadGather::Filters
  SERVER_MANAGER_XML RadGather.xml
  XML_DOCUMENTATION  OFF)
