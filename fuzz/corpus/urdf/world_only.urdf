<robot name="r"><link name="world"/></robot>
